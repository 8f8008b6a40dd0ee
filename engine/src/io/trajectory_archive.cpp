#include "io/trajectory_archive.hpp"

#include <unistd.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "io/atomic_file.hpp"
#include "kestrel/error.hpp"
#include "kestrel/so3.hpp"

namespace kestrel {
namespace fs = std::filesystem;

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// NEES of the pose error against the truth (NaN when it cannot be formed).
double Nees(const RecordedState& s, const NavState& truth, bool truth_attitude) {
  long n = s.pose_cov.rows();
  if (n != 3 && n != 6) return std::numeric_limits<double>::quiet_NaN();
  if (n == 6 && !truth_attitude) {  // a position-only truth: the position block
    RecordedState p = s;
    p.pose_cov = s.pose_cov.bottomRightCorner(3, 3);
    return Nees(p, truth, true);
  }
  Eigen::VectorXd e(n);
  if (n == 3) {
    e = truth.p_W - s.x.p_W;
  } else {
    // R_true = R_est Exp(e_phi), p_true = p_est + e_p (the tangent the covariance is of).
    e.head<3>() = so3::Log(s.x.q_WB.conjugate() * truth.q_WB);
    e.tail<3>() = truth.p_W - s.x.p_W;
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(s.pose_cov);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all())
    return std::numeric_limits<double>::quiet_NaN();
  return e.dot(ldlt.solve(e));
}

}  // namespace

TrajectoryRecorder::TrajectoryRecorder(Options options, const std::string& dir)
    : options_(std::move(options)), metrics_(options_.alignment) {
  if (options_.tum) {
    outputs_.push_back(std::make_unique<Output>());
    tum_ = outputs_.back().get();
    Open(*tum_, "trajectory_" + options_.name + ".tum", dir);
  }
  if (options_.csv) {
    outputs_.push_back(std::make_unique<Output>());
    csv_ = outputs_.back().get();
    Open(*csv_, "states_" + options_.name + ".csv", dir);
    std::ostream& os = csv_->out();
    os << "t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz";
    if (options_.sigma_columns)
      os << ",sig_rx,sig_ry,sig_rz,sig_px,sig_py,sig_pz,sig_vx,sig_vy,sig_vz,sig_bax,sig_bay,sig_baz,sig_bgx,sig_bgy,sig_bgz";
    if (options_.nees_column) os << ",nees";
    os << '\n';
  }
}

TrajectoryRecorder::~TrajectoryRecorder() {
  if (committed_) return;
  for (auto& o : outputs_) {
    if (o->pending.empty()) continue;
    o->stream.close();
    std::remove(o->pending.c_str());
  }
}

void TrajectoryRecorder::Open(Output& o, const std::string& file, const std::string& dir) {
  o.file = file;
  if (dir.empty()) return;
  EnsureDirectory(dir);
  o.pending = (fs::path(dir) / file).string() + ".tmp." + std::to_string(::getpid());
  o.stream.open(o.pending, std::ios::binary | std::ios::trunc);
  if (!o.stream) throw Error(o.pending + ": cannot open for writing");
}

void TrajectoryRecorder::Add(RecordedState s) {
  if (count_ == 0) first_stamp_ = s.stamp;
  ++count_;
  last_ = s;
  last_.pose_cov.resize(0, 0);
  if (options_.keep_states) kept_.push_back(s);
  pending_.push_back(std::move(s));
  if (!options_.has_truth) {  // nothing to wait for: the row goes out now
    static const TruthTrack kNoTruth;
    Settle(kNoTruth, false);
  }
}

void TrajectoryRecorder::Settle(const TruthTrack& truth, bool final) {
  while (!pending_.empty()) {
    const RecordedState& s = pending_.front();
    double nees = std::numeric_limits<double>::quiet_NaN();
    if (options_.has_truth) {
      if (!final && !truth.Settled(s.stamp)) break;  // its truth has not arrived yet
      if (auto xt = truth.At(s.stamp)) {
        metrics_.Add(s.x, *xt, truth.has_attitude());
        // The NEES is of the estimate in its own frame: not with an alignment.
        if (options_.alignment == Alignment::kNone) nees = Nees(s, *xt, truth.has_attitude());
        if (std::isfinite(nees)) {
          nees_sum_ += nees;
          ++nees_n_;
          nees_dim_ = static_cast<int>(s.pose_cov.rows());
        }
      }
    }
    Write(s, nees);
    pending_.pop_front();
  }
}

void TrajectoryRecorder::Write(const RecordedState& s, double nees) {
  const NavState& x = s.x;
  if (tum_) {
    tum_->out() << FormatSeconds(s.stamp) << ' ' << Num(x.p_W.x()) << ' ' << Num(x.p_W.y()) << ' '
                << Num(x.p_W.z()) << ' ' << Num(x.q_WB.x()) << ' ' << Num(x.q_WB.y()) << ' '
                << Num(x.q_WB.z()) << ' ' << Num(x.q_WB.w()) << '\n';
  }
  if (csv_) {
    std::ostream& os = csv_->out();
    os << FormatSeconds(s.stamp);
    for (double v : {x.p_W.x(), x.p_W.y(), x.p_W.z(), x.q_WB.x(), x.q_WB.y(), x.q_WB.z(), x.q_WB.w(),
                     x.v_W.x(), x.v_W.y(), x.v_W.z(), x.ba.x(), x.ba.y(), x.ba.z(), x.bg.x(), x.bg.y(),
                     x.bg.z()})
      os << ',' << Num(v);
    if (options_.sigma_columns)
      for (int i = 0; i < NavState::kTangentDim; ++i)
        os << ',' << Num(s.sigma ? (*s.sigma)[i] : std::numeric_limits<double>::quiet_NaN());
    if (options_.nees_column) os << ',' << Num(nees);
    os << '\n';
  }
  for (auto& o : outputs_)
    if (!o->pending.empty() && !o->stream) throw Error(o->pending + ": write failed (disk full?)");
}

std::vector<std::string> TrajectoryRecorder::Commit(const std::string& dir) {
  std::vector<std::string> paths;
  EnsureDirectory(dir);
  for (auto& o : outputs_) {
    const std::string path = (fs::path(dir) / o->file).string();
    if (o->pending.empty()) {
      WriteFileAtomically(path, o->memory.str());
    } else {
      o->stream.close();
      if (!o->stream) throw Error(o->pending + ": write failed (disk full?)");
      if (fs::path(o->pending).parent_path() != fs::path(path).parent_path())
        throw Error(path + ": the run streamed this file into " + o->pending + ", another folder");
      if (std::rename(o->pending.c_str(), path.c_str()) != 0)
        throw Error(path + ": cannot rename " + o->pending + " to it");
    }
    paths.push_back(path);
  }
  committed_ = true;
  return paths;
}

TrajectoryRecorder& TrajectoryArchive::Final(int body, const std::string& name, bool sigma_columns, bool has_truth) {
  auto& r = final_[body];
  if (!r) r = std::make_unique<TrajectoryRecorder>(
              TrajectoryRecorder::Options{name, tum_, csv_, sigma_columns, false, has_truth,
                                          alignment_.count(body) ? alignment_[body] : Alignment::kNone,
                                          keep_states_},
              dir_);
  return *r;
}

TrajectoryRecorder& TrajectoryArchive::Realtime(int body, const std::string& name, bool covariance, bool has_truth) {
  auto& r = realtime_[body];
  if (!r) r = std::make_unique<TrajectoryRecorder>(
              TrajectoryRecorder::Options{name + ".realtime", tum_, csv_, covariance, covariance, has_truth,
                                          alignment_.count(body) ? alignment_[body] : Alignment::kNone,
                                          keep_states_},
              dir_);
  return *r;
}

const TrajectoryRecorder* TrajectoryArchive::FinalOf(int body) const {
  auto it = final_.find(body);
  return it == final_.end() ? nullptr : it->second.get();
}

const TrajectoryRecorder* TrajectoryArchive::RealtimeOf(int body) const {
  auto it = realtime_.find(body);
  return it == realtime_.end() ? nullptr : it->second.get();
}

void TrajectoryArchive::Settle(int body, const TruthTrack& truth, bool final) {
  for (auto* m : {&final_, &realtime_}) {
    auto it = m->find(body);
    if (it != m->end()) it->second->Settle(truth, final);
  }
}

Time TrajectoryArchive::OldestPending(int body) const {
  Time t = std::numeric_limits<Time>::max();
  for (const auto* m : {&final_, &realtime_}) {
    auto it = m->find(body);
    if (it != m->end()) t = std::min(t, it->second->OldestPending());
  }
  return t;
}

std::vector<std::string> TrajectoryArchive::Commit(const std::string& dir) {
  std::vector<std::string> paths;
  std::set<int> bodies;
  for (auto* m : {&final_, &realtime_})
    for (auto& [body, r] : *m) bodies.insert(body);
  for (int b : bodies)  // per body: its trajectory, then its real-time one
    for (auto* m : {&final_, &realtime_}) {
      auto it = m->find(b);
      if (it == m->end()) continue;
      for (auto& p : it->second->Commit(dir)) paths.push_back(p);
    }
  return paths;
}

}  // namespace kestrel
