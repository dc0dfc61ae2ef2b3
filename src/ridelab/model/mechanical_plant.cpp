#include "ridelab/model/mechanical_plant.hpp"

#include <algorithm>
#include <stdexcept>

namespace ridelab::model {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::logic_error("MechanicalPlant: " + what);
}

}  // namespace

std::size_t Plant::signal_index(const std::string& name) const noexcept {
  const auto& s = signals();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i].name == name) return i;
  return s.size();
}

MechanicalPlant::MechanicalPlant(MechanicalPlantSpec spec)
    : kind_(std::move(spec.kind)),
      model_(std::move(spec.model)),
      contacts_(std::move(spec.contacts)),
      corners_(std::move(spec.corners)),
      pack_(std::move(spec.cargo)) {
  n_ = model_.size();
  m_ = model_.actuators.size();
  c_ = model_.contacts.size();
  width_ = 2 * n_ + m_ + 2 * c_ + 1;
  require(width_ <= kMaxInputs, "too many states and inputs");
  require(contacts_.size() == c_ && corners_.size() == m_, "contacts or corners do not match");
  const auto ni = static_cast<Eigen::Index>(n_);
  for (const auto& d : model_.dofs)
    states_.push_back(d);
  for (const auto& d : model_.dofs) {
    // body_m -> body_velocity_m_s, pitch_rad -> pitch_rate_rad_s
    if (d.size() > 4 && d.compare(d.size() - 4, 4, "_rad") == 0)
      states_.push_back(d.substr(0, d.size() - 4) + "_rate_rad_s");
    else if (d.size() > 2 && d.compare(d.size() - 2, 2, "_m") == 0)
      states_.push_back(d.substr(0, d.size() - 2) + "_velocity_m_s");
    else
      states_.push_back(d + "_rate");
  }

  // the accelerations as a linear map of z = [q; q'; u; w; w'; delta]
  const Eigen::MatrixXd Minv = model_.M.inverse();
  Eigen::MatrixXd acc(ni, static_cast<Eigen::Index>(width_));
  Eigen::VectorXd g = Eigen::VectorXd::Zero(ni);
  if (pack_) {
    require(pack_->g.size() == ni && pack_->cargo_dof < n_, "bad packaging contact");
    g = pack_->g;
    nonlinear_ = !pack_->restrained;
  }
  acc << -Minv * model_.K, -Minv * model_.C, Minv * model_.Bu, Minv * model_.Kw, Minv * model_.Cw,
      Minv * g;
  deriv_.resize(n_ * width_);
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = 0; j < width_; ++j)
      deriv_[i * width_ + j] = acc(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));

  rows_ = spec.signals.size();
  output_.resize(rows_ * width_);
  output_rows_.resize(rows_ * width_);
  for (std::size_t r = 0; r < spec.signals.size(); ++r) {
    const LinearSignal& s = spec.signals[r];
    const auto sized = [](const Eigen::VectorXd& v, std::size_t size) {
      return v.size() == 0 ? Eigen::VectorXd::Zero(static_cast<Eigen::Index>(size)) : v;
    };
    const Eigen::VectorXd q = sized(s.q, n_), qd = sized(s.qd, n_), qdd = sized(s.qdd, n_),
                          u = sized(s.u, m_), w = sized(s.w, c_), wd = sized(s.wd, c_);
    require(q.size() == ni && qd.size() == ni && qdd.size() == ni &&
                u.size() == static_cast<Eigen::Index>(m_) &&
                w.size() == static_cast<Eigen::Index>(c_) &&
                wd.size() == static_cast<Eigen::Index>(c_),
            "signal " + s.info.name + " has the wrong size");
    Eigen::RowVectorXd row = qdd.transpose() * acc;
    row.segment(0, ni) += q.transpose();
    row.segment(ni, ni) += qd.transpose();
    row.segment(2 * ni, static_cast<Eigen::Index>(m_)) += u.transpose();
    row.segment(2 * ni + static_cast<Eigen::Index>(m_), static_cast<Eigen::Index>(c_)) +=
        w.transpose();
    row.segment(2 * ni + static_cast<Eigen::Index>(m_ + c_), static_cast<Eigen::Index>(c_)) +=
        wd.transpose();
    for (std::size_t j = 0; j < width_; ++j)
      output_[j * rows_ + r] = output_rows_[r * width_ + j] = row(static_cast<Eigen::Index>(j));
    infos_.push_back(s.info);
  }
  // an acceleration made of the dofs' accelerations alone, and a velocity of the same rates
  const auto only = [](const LinearSignal& s, const Eigen::VectorXd LinearSignal::*part) {
    for (const auto* v : {&s.q, &s.qd, &s.qdd, &s.u, &s.w, &s.wd})
      if (v != &(s.*part) && v->size() > 0 && !v->isZero(0)) return false;
    return (s.*part).size() > 0 && !(s.*part).isZero(0);
  };
  velocity_of_.assign(rows_, rows_ + (pack_ ? 2 : 0));
  for (std::size_t a = 0; a < rows_; ++a) {
    if (!only(spec.signals[a], &LinearSignal::qdd)) continue;
    for (std::size_t v = 0; v < rows_; ++v)
      if (only(spec.signals[v], &LinearSignal::qd) && spec.signals[v].qd == spec.signals[a].qdd)
        velocity_of_[a] = v;
  }
  if (pack_) {
    const std::string& p = pack_->prefix;
    cargo_signals_.present = true;
    cargo_signals_.restrained = pack_->restrained;
    cargo_signals_.mass_kg = pack_->mass_kg;
    const auto find = [&](const std::string& name) {
      for (std::size_t i = 0; i < infos_.size(); ++i)
        if (infos_[i].name == name) return i;
      throw std::logic_error("MechanicalPlant: no signal " + name);
    };
    cargo_signals_.position = find(p + "m");
    cargo_signals_.velocity = find(p + "velocity_m_s");
    cargo_signals_.acceleration = find(p + "accel_m_s2");
    cargo_signals_.relative_velocity = find(p + "relative_velocity_m_s");
    cargo_signals_.gap = infos_.size();
    infos_.push_back({p + "floor_gap_m", "m", "cargo gap above its packaging"});
    cargo_signals_.contact_force = infos_.size();
    infos_.push_back({p + "contact_force_N", "N", "packaging force on the cargo"});
  }
  floor_ = infos_.size();
  for (std::size_t i = 0; i < infos_.size(); ++i)
    if (infos_[i].name == spec.floor_signal) floor_ = i;
  require(floor_ < infos_.size(), "no floor signal " + spec.floor_signal);
  for (const Corner& c : corners_)
    require(
        std::max({c.deflection, c.velocity, c.acceleration, c.body_velocity, c.body_acceleration,
                  c.wheel_velocity, c.wheel_acceleration, c.tyre_force, c.force}) < infos_.size(),
        "corner " + c.actuator + " names a missing signal");
}

std::size_t MechanicalPlant::fill_inputs(const double* x, const double* u, const RoadInput* road,
                                         double* z, double* contact_force,
                                         double* gap) const noexcept {
  std::size_t k = 0;
  for (std::size_t i = 0; i < 2 * n_; ++i)
    z[k++] = x[i];
  for (std::size_t i = 0; i < m_; ++i)
    z[k++] = u[i];
  for (std::size_t i = 0; i < c_; ++i)
    z[k++] = road[i].height_m;
  for (std::size_t i = 0; i < c_; ++i)
    z[k++] = road[i].rate_m_per_s;
  double delta = 0;
  if (pack_) {
    double e = 0, e_rate = 0;  // the packaging's elongation (cargo minus floor) and its rate
    for (std::size_t i = 0; i < n_; ++i) {
      e += pack_->g[static_cast<Eigen::Index>(i)] * x[i];
      e_rate += pack_->g[static_cast<Eigen::Index>(i)] * x[n_ + i];
    }
    const double weight = pack_->mass_kg * kGravity_m_s2;
    const double linear = weight - pack_->stiffness_N_per_m * e - pack_->damping_N_s_per_m * e_rate;
    double force = linear, lifted = 0;
    if (!pack_->restrained) {
      const double compression = weight / pack_->stiffness_N_per_m - e;
      force = compression > 0 ? std::max(0.0, linear) : 0.0;
      lifted = std::max(0.0, -compression);
    }
    delta = force - linear;
    if (contact_force) *contact_force = force;
    if (gap) *gap = lifted;
  }
  z[k++] = delta;
  return k;
}

void MechanicalPlant::derivatives(const double* x, const double* u, const RoadInput* road,
                                  double* dxdt) const noexcept {
  double z[kMaxInputs];
  fill_inputs(x, u, road, z, nullptr, nullptr);
  for (std::size_t i = 0; i < n_; ++i) {
    dxdt[i] = x[n_ + i];
    const double* row = &deriv_[i * width_];
    double v = 0;
    for (std::size_t j = 0; j < width_; ++j)
      v += row[j] * z[j];
    dxdt[n_ + i] = v;
  }
}

void MechanicalPlant::observe(const double* x, const double* u, const RoadInput* road,
                              double* y) const noexcept {
  double z[kMaxInputs];
  double contact = 0, gap = 0;
  fill_inputs(x, u, road, z, &contact, &gap);
  for (std::size_t r = 0; r < rows_; ++r)
    y[r] = 0;
  const double* col = output_.data();
  for (std::size_t j = 0; j < width_; ++j, col += rows_) {
    const double zj = z[j];
    if (zj == 0) continue;
    for (std::size_t r = 0; r < rows_; ++r)
      y[r] += col[r] * zj;
  }
  if (pack_) {
    y[cargo_signals_.gap] = gap;
    y[cargo_signals_.contact_force] = contact;
  }
}

void MechanicalPlant::observe_both(const double* x, const double* previous, const double* u,
                                   const RoadInput* road, const double* seen,
                                   double* y) const noexcept {
  (void)x;
  (void)road;
  // the signals are linear in the forces: add the change's columns to what was seen
  for (std::size_t r = 0; r < infos_.size(); ++r)
    y[r] = seen[r];
  for (std::size_t k = 0; k < m_; ++k) {
    const double du = u[k] - previous[k];
    if (du == 0) continue;
    const double* col = &output_[(2 * n_ + k) * rows_];
    for (std::size_t r = 0; r < rows_; ++r)
      y[r] += col[r] * du;
  }
}

}  // namespace ridelab::model
