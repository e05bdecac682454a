#include "analysis/ensemble.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

namespace granwave::analysis {

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
}

FieldAccumulator::FieldAccumulator(std::size_t size) : count_(size, 0), mean_(size, 0.0), m2_(size, 0.0) {}

void FieldAccumulator::add(const std::vector<double>& sample) {
  if (samples_ == 0 && mean_.empty()) {
    count_.assign(sample.size(), 0);
    mean_.assign(sample.size(), 0.0);
    m2_.assign(sample.size(), 0.0);
  }
  if (sample.size() != mean_.size())
    throw InputError("ensemble: sample of " + std::to_string(sample.size()) + " values, expected " +
                     std::to_string(mean_.size()));
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const double v = sample[i];
    if (!std::isfinite(v)) continue;
    const double n = static_cast<double>(++count_[i]);
    const double d = v - mean_[i];
    mean_[i] += d / n;
    m2_[i] += d * (v - mean_[i]);
  }
  ++samples_;
}

std::vector<double> FieldAccumulator::mean() const {
  std::vector<double> out(mean_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = count_[i] > 0 ? mean_[i] : kNan;
  return out;
}

std::vector<double> FieldAccumulator::std_dev() const {
  std::vector<double> out(mean_.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = count_[i] > 1 ? std::sqrt(std::max(m2_[i], 0.0) / static_cast<double>(count_[i] - 1)) : kNan;
  return out;
}

std::vector<double> FieldAccumulator::std_error() const {
  std::vector<double> out = std_dev();
  for (std::size_t i = 0; i < out.size(); ++i) out[i] /= std::sqrt(static_cast<double>(std::max<long>(count_[i], 1)));
  return out;
}

ScalarStats scalar_stats(const std::vector<double>& values) {
  FieldAccumulator acc(1);
  for (double v : values) acc.add({v});
  ScalarStats s;
  s.n = acc.counts()[0];
  s.mean = acc.mean()[0];
  s.std_dev = acc.std_dev()[0];
  s.std_error = acc.std_error()[0];
  return s;
}

void ResponseField::validate(const std::string& what) const {
  const std::size_t n = static_cast<std::size_t>(std::max(nx, 0)) * static_cast<std::size_t>(std::max(ny, 0));
  if (nx <= 0 || ny <= 0) throw InputError(what + ": empty static field (nx = " + std::to_string(nx) +
                                           ", ny = " + std::to_string(ny) + ")");
  if (x.size() != static_cast<std::size_t>(nx)) throw InputError(what + ": " + std::to_string(x.size()) +
                                                                 " column positions for nx = " + std::to_string(nx));
  for (const auto* f : {&xx, &yy, &xy})
    if (f->size() != n)
      throw InputError(what + ": static field has " + std::to_string(f->size()) + " values, expected ny x nx = " +
                       std::to_string(n));
  for (const auto* f : {&xx_error, &yy_error, &xy_error})
    if (!f->empty() && f->size() != n) throw InputError(what + ": standard errors do not match the field's size");
}

ResponseField average_fields(const std::vector<ResponseField>& fields) {
  if (fields.empty()) throw InputError("ensemble: no realisation to average");
  int x_lo = std::numeric_limits<int>::min(), x_hi = std::numeric_limits<int>::max();
  int y_lo = x_lo, y_hi = x_hi;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    fields[k].validate("ensemble: realisation " + std::to_string(k));
    x_lo = std::max(x_lo, fields[k].ix_min);
    x_hi = std::min(x_hi, fields[k].ix_min + fields[k].nx - 1);
    y_lo = std::max(y_lo, fields[k].iy_min);
    y_hi = std::min(y_hi, fields[k].iy_min + fields[k].ny - 1);
  }
  if (x_lo > x_hi || y_lo > y_hi) throw InputError("ensemble: the realisations' grids have no cell in common");

  ResponseField out;
  out.ix_min = x_lo;
  out.iy_min = y_lo;
  out.nx = x_hi - x_lo + 1;
  out.ny = y_hi - y_lo + 1;
  out.samples = static_cast<long>(fields.size());
  const std::size_t n = static_cast<std::size_t>(out.nx) * static_cast<std::size_t>(out.ny);
  FieldAccumulator axx(n), ayy(n), axy(n), acx(static_cast<std::size_t>(out.nx));
  std::vector<double> sxx(n), syy(n), sxy(n), cx(static_cast<std::size_t>(out.nx));
  for (const ResponseField& f : fields) {
    for (int iy = y_lo; iy <= y_hi; ++iy)
      for (int ix = x_lo; ix <= x_hi; ++ix) {
        const std::size_t src = f.index(ix, iy), dst = out.index(ix, iy);
        sxx[dst] = f.xx[src];
        syy[dst] = f.yy[src];
        sxy[dst] = f.xy[src];
      }
    for (int ix = x_lo; ix <= x_hi; ++ix) cx[static_cast<std::size_t>(ix - x_lo)] = f.x[static_cast<std::size_t>(ix - f.ix_min)];
    axx.add(sxx);
    ayy.add(syy);
    axy.add(sxy);
    acx.add(cx);
  }
  out.x = acx.mean();
  out.xx = axx.mean();
  out.yy = ayy.mean();
  out.xy = axy.mean();
  if (fields.size() > 1) {
    out.xx_error = axx.std_error();
    out.yy_error = ayy.std_error();
    out.xy_error = axy.std_error();
  }
  return out;
}

}  // namespace granwave::analysis
