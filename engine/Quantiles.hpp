#pragma once

namespace cropline::engine {

// The quantile and distribution functions cropline draws and estimates with, behind one door:
// only Quantiles.cpp includes Boost.Math, whose templates take a quarter of a minute to compile
// in each file that uses them. The normal quantile, which every truncated normal and lognormal
// draw calls, is Wichura's AS 241 in double precision: a third of the cost of Boost's in double
// and an eighth of its default, in long double (engine_bench). The others are Boost's.
class Quantiles {
 public:
  static double normal(double p);  // standard normal quantile; -inf at 0, +inf at 1
  static double normal_cdf(double z);
  static double normal_pdf(double z);
  static double student_t(double dof, double p);
  static double beta(double a, double b, double p);
  static double gamma(double shape, double p);  // unit scale
  static double tgamma(double x);               // the gamma function
};

}  // namespace cropline::engine
