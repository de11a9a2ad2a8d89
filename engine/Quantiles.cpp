#include "engine/Quantiles.hpp"

#include <cmath>
#include <limits>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/gamma.hpp>

namespace cropline::engine {
namespace {

namespace bm = boost::math;
using InDouble = bm::policies::policy<bm::policies::promote_double<false>>;
const bm::normal_distribution<double, InDouble> kStd(0.0, 1.0);

}  // namespace

// Wichura's algorithm AS 241 (PPND16, Applied Statistics 37, 1988): rational approximations
// accurate to about 1 part in 10^16, a central one for 0.075 <= p <= 0.925 and two in
// r = sqrt(-log(min(p, 1 - p))) for the tails. Within 1e-15, relative, of Boost's
// quantile in double (2^20 uniform probabilities); 1 - p is exact for p >= 0.5.
namespace {
namespace wichura {

// The coefficients of r^0 .. r^7, as the paper prints them.
using Coefficients = double[8];
constexpr Coefficients kCentralA = {
    3.387132872796366608,  133.14166789178437745, 1971.5909503065514427, 13731.693765509461125,
    45921.953931549871457, 67265.770927008700853, 33430.575583588128105, 2509.0809287301226727};
constexpr Coefficients kCentralB = {1.0,
                                    42.313330701600911252,
                                    687.1870074920579083,
                                    5394.1960214247511077,
                                    21213.794301586595867,
                                    39307.89580009271061,
                                    28729.085735721942674,
                                    5226.495278852545925};
constexpr Coefficients kNearC = {1.42343711074968357734,   4.6303378461565452959,
                                 5.7694972214606914055,    3.64784832476320460504,
                                 1.27045825245236838258,   0.24178072517745061177,
                                 0.0227238449892691845833, 7.7454501427834140764e-4};
constexpr Coefficients kNearD = {1.0,
                                 2.05319162663775882187,
                                 1.6763848301838038494,
                                 0.68976733498510000455,
                                 0.14810397642748007459,
                                 0.0151986665636164571966,
                                 5.475938084995344946e-4,
                                 1.05075007164441684324e-9};
constexpr Coefficients kFarE = {6.6579046435011037772,     5.4637849111641143699,
                                1.7848265399172913358,     0.29656057182850489123,
                                0.026532189526576123093,   0.0012426609473880784386,
                                2.71155556874348757815e-5, 2.01033439929228813265e-7};
constexpr Coefficients kFarF = {1.0,
                                0.59983220655588793769,
                                0.13692988092273580531,
                                0.0148753612908506148525,
                                7.868691311456132591e-4,
                                1.8463183175100546818e-5,
                                1.4215117583164458887e-7,
                                2.04426310338993978564e-15};

double ratio(const Coefficients& num, const Coefficients& den, double r) {
  double n = num[7], d = den[7];
  for (int k = 6; k >= 0; --k) {
    n = n * r + num[k];
    d = d * r + den[k];
  }
  return n / d;
}

}  // namespace wichura
}  // namespace

double Quantiles::normal(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    if (p == 0.0) return -std::numeric_limits<double>::infinity();
    if (p == 1.0) return std::numeric_limits<double>::infinity();
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double q = p - 0.5;
  if (std::fabs(q) <= 0.425)
    return q * wichura::ratio(wichura::kCentralA, wichura::kCentralB, 0.180625 - q * q);
  const double r = std::sqrt(-std::log(q < 0 ? p : 1.0 - p));
  const double x = r <= 5.0 ? wichura::ratio(wichura::kNearC, wichura::kNearD, r - 1.6)
                            : wichura::ratio(wichura::kFarE, wichura::kFarF, r - 5.0);
  return q < 0 ? -x : x;
}

double Quantiles::normal_cdf(double z) {
  return bm::cdf(kStd, z);
}

double Quantiles::normal_pdf(double z) {
  return bm::pdf(kStd, z);
}

double Quantiles::student_t(double dof, double p) {
  return bm::quantile(bm::students_t_distribution<double>(dof), p);
}

double Quantiles::beta(double a, double b, double p) {
  return bm::quantile(bm::beta_distribution<double>(a, b), p);
}

double Quantiles::gamma(double shape, double p) {
  return bm::quantile(bm::gamma_distribution<double>(shape), p);
}

double Quantiles::tgamma(double x) {
  return bm::tgamma(x);
}

}  // namespace cropline::engine
