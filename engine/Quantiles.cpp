#include "engine/Quantiles.hpp"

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

double Quantiles::normal(double p) {
  return bm::quantile(kStd, p);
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
