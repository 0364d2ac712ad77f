// The sample that tests/evidence_test.py's "mutation-schemata" case mutates
// two ways, each mutant once written into the source (the classic runner)
// and once chosen by the schema's switch, and whose outputs must agree. It
// holds the constructs of the core that the schema must get right or leave
// to the classic runner: conditions, loops, returns, declarations,
// assignments, expressions over several lines, comments and strings inside
// expressions, lambdas, dropped statements, places where no run-time
// switch may stand (a template argument, a case label, a constexpr
// context) and one where it may (an array bound: g++ makes the array
// variable-length, which behaves as the mutated constant does), and a
// choice between two expression-template types (chosen between their values).
#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace {

constexpr int kBound = 4;  // a constant expression: no switch may stand here
const double kScale = 0.5;

// A constexpr constructor whose body's lines do not say constexpr (as
// table.h's Directions): evaluated at compile time, so no switch may stand
// in it; the member initializer's braces stand before its body.
struct Odd {
  std::array<int, 3> v;
  constexpr Odd() : v{} {
    for (int i = 0; i < 3; ++i) v[i] = i * 2 + 1;
  }
};
constexpr Odd kOdd{};

struct Acc {
  double sum = 0.0;
  int count = 0;
};

bool Positive(double x) {
  if (x > 0.0) return true;
  return false;
}

double Clamp(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

int Classify(int k) {
  switch (k % 3) {
    case 0:
      return 10;
    case 1:
      return k * 2;
    default:
      break;
  }
  return -1;
}

std::string Describe(int n, const std::string& name) {
  std::string out = name + ":" + std::to_string(n);
  if (n >= 2 && name != "skip")  // a comment after the condition
    out += "+";
  return out;
}

double Weighted(const std::vector<double>& v) {
  Acc acc;
  for (std::size_t i = 0; i < v.size(); ++i) {
    acc.sum += v[i] * kScale +
               1.0 /* a comment inside */ * static_cast<double>(i);
    acc.count = acc.count + 1;
  }
  const double mean = acc.count > 0 ? acc.sum / acc.count : 0.0;
  return mean;
}

template <int N>
int Sum(const std::array<int, N>& a) {
  int s = 0;
  for (int i = 0; i < N; ++i) s += a[static_cast<std::size_t>(i)];
  return s;
}

// A small expression template, as Eigen's: p + q and p - q are values of two
// types, so the switch between them chooses between their plain values.
struct Vec2;
template <int Op>
struct Vec2Expr {
  using PlainObject = Vec2;  // as Eigen's expressions name their value type
  const Vec2& l;
  const Vec2& r;
  double X() const;
  double Y() const;
};
struct Vec2 {
  using PlainObject = Vec2;
  double x = 0.0, y = 0.0;
  Vec2(double x0, double y0) : x(x0), y(y0) {}
  template <int Op>
  Vec2(const Vec2Expr<Op>& e) : x(e.X()), y(e.Y()) {}  // NOLINT: implicit, as Eigen's
};
template <int Op>
double Vec2Expr<Op>::X() const { return Op == 0 ? l.x + r.x : l.x - r.x; }
template <int Op>
double Vec2Expr<Op>::Y() const { return Op == 0 ? l.y + r.y : l.y - r.y; }
Vec2Expr<0> operator+(const Vec2& a, const Vec2& b) { return {a, b}; }
Vec2Expr<1> operator-(const Vec2& a, const Vec2& b) { return {a, b}; }

}  // namespace

int main() {
  std::vector<double> v;
  for (int i = 0; i < kBound; ++i) v.push_back(static_cast<double>(i) - 1.5);
  int positives = 0;
  for (double x : v) {
    if (Positive(x) || x == -1.5) positives += 1;
  }
  std::printf("positives %d\n", positives);
  std::printf("odd %d %d %d\n", kOdd.v[0], kOdd.v[1], kOdd.v[2]);
  std::printf("clamp %.3f %.3f %.3f\n", Clamp(-2.0, -1.0, 1.0), Clamp(0.25, -1.0, 1.0), Clamp(3.0, -1.0, 1.0));
  for (int k = 0; k < 5; k++) std::printf("classify %d %d\n", k, Classify(k));
  std::printf("%s %s %s\n", Describe(1, "a").c_str(), Describe(2, "b").c_str(), Describe(3, "skip").c_str());
  std::printf("weighted %.4f\n", Weighted(v));
  const std::array<int, 3> a{1, 2, 3};
  std::printf("sum %d\n", Sum<3>(a));
  int budget = 7;
  while (budget > 2 && budget != 5) budget -= 1;
  std::printf("budget %d\n", budget);
  // A shift written with spaces: its second > is no template bracket.
  for (int k = 0; k < 4; ++k) std::printf("bit %d %d\n", k, (k >> 1) & 1);
  auto twice = [&](int n) { return n * 2 + budget; };
  std::printf("twice %d\n", twice(4));
  int flags[kBound + 1] = {};
  flags[1] = 1;
  std::printf("flags %d %d\n", flags[0], flags[1]);
  const Vec2 p{1.0, 2.0}, q{0.25, 0.5};
  const Vec2 sum = p + q;
  std::printf("vec %.3f %.3f\n", sum.x, sum.y);
  return 0;
}
