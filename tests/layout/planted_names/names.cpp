// Planted for layout:catch-names-check-catches-planted-names: two names that
// would hang Catch's console reporter and two that would not.
TEST_CASE("fine: a colon early, then words", "[planted]") {
  SECTION("a capsule whose nearest point to the centre is beyond the circumscribed ball: refused by it") {}
  SECTION("no colon at all, however long the name is, wraps at the left margin as usual") {}
}
TEST_CASE("a test case name that runs on for sixty-five characters or so: and more", "[planted]") {}
TEST_CASE("short: averyveryveryveryveryveryveryveryveryveryveryveryveryveryverylongword", "[planted]") {}
