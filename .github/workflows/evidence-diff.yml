# The evidence of a pull request against its base: a quick bundle of each
# (scripts/evidence.py --profile quick), compared by scripts/evidence.py --diff,
# and the summary posted as a comment on the pull request. The same commands
# run on one machine: see docs/evidence.md, "Change impact".
name: evidence-diff
on:
  pull_request:
permissions:
  contents: read
  pull-requests: write
jobs:
  bundle:
    runs-on: ubuntu-latest
    container: debian:bookworm
    strategy:
      fail-fast: false
      matrix:
        side: [base, head]
    steps:
      - run: apt-get update && apt-get install -y git sudo
      - uses: actions/checkout@v4
        with:
          ref: ${{ matrix.side == 'base' && github.event.pull_request.base.sha || github.event.pull_request.head.sha }}
      - run: bash scripts/setup.sh
      # The verdict may fail: the comparison is wanted either way.
      - run: /usr/bin/python3 scripts/evidence.py --profile quick --out "bundle-${{ matrix.side }}" || true
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: bundle-${{ matrix.side }}
          path: bundle-${{ matrix.side }}
  comment:
    needs: bundle
    if: always()
    runs-on: ubuntu-latest
    container: debian:bookworm
    steps:
      - run: apt-get update && apt-get install -y git python3 python3-jinja2 python3-jsonschema python3-yaml gh
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with: {path: bundles}
      - run: /usr/bin/python3 scripts/evidence.py --diff bundles/bundle-base bundles/bundle-head > evidence-diff.md
      - run: gh pr comment "${{ github.event.pull_request.number }}" --repo "${{ github.repository }}" --body-file evidence-diff.md
        env:
          GH_TOKEN: ${{ github.token }}
      - uses: actions/upload-artifact@v4
        with: {name: evidence-diff, path: evidence-diff.md}
