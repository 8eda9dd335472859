// eigen_compare.cpp - eigrot's single-rotation functions and batch kernels
// side by side with Eigen's own Geometry module (issue #13): time per
// rotation and max error against a long double reference (reference_ld.hpp),
// float64 and float32, in one table.
//
//   eigen_compare [--out DIR] [--rounds R] [--only OP:IMPL:MODE --iters K]
//
// Timing: N = 4096 inputs (in cache), all different, read from arrays and
// written to arrays, so nothing is hoisted out of the loop; each candidate is
// a loop in a noinline function with the call inlined into it (the way C++
// code calls a header-only function). "single": eigrot::f / Eigen's API on
// Eigen objects one at a time; "batch": eigrot::batch::f on contiguous raw
// arrays (eigrot's layout) against Eigen's API in a loop over Eigen::Map of
// raw arrays (Eigen's layout). The candidates of a row are timed round-robin,
// R rounds (default 201) of >= 0.1 ms each; the minimum per candidate is
// reported (CPU-bound code on a loaded machine: the minimum is the
// undisturbed time) and the ratio of minima, plus the ratio of medians.
// --only OP:IMPL:MODE:DTYPE (IMPL eigrot|eigen, MODE single|batch, DTYPE
// float64|float32) runs one candidate K times over the N inputs and nothing
// else, for instruction counts that do not depend on the machine's load:
//   valgrind --tool=callgrind --toggle-collect='*run_loop*' eigen_compare --only ...
// (the total Ir divided by K times N = instructions per rotation;
// benchmarks/cpp/count.sh does that for a list of rows).
//
// Output: a markdown table on stdout and in DIR/eigen_compare.md, the same as
// JSON in DIR/eigen_compare.json (DIR default: benchmarks/results).
#include <eigrot/axis_angle.hpp>
#include <eigrot/batch.hpp>
#include <eigrot/euler.hpp>
#include <eigrot/quaternion.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "reference_ld.hpp"

using ref::LD;

namespace {

constexpr int N = 4096;

template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Quat = Eigen::Quaternion<T>;

// ---------------------------------------------------------------- inputs
struct EulerCase {
  const char* name;       // eigrot's sequence string (intrinsic)
  int i, j, k;            // Eigen's eulerAngles(i, j, k)
  bool near_lock;         // middle angle 1e-12 .. 1e-3 rad from its singular value
};
const EulerCase kEuler[] = {
    {"XYZ", 0, 1, 2, false}, {"ZYX", 2, 1, 0, false}, {"ZXZ", 2, 0, 2, false},
    {"XYZ", 0, 1, 2, true},  {"ZXZ", 2, 0, 2, true},
};
constexpr int kNumEuler = sizeof(kEuler) / sizeof(kEuler[0]);

template <class T>
struct Data {
  // long double truth of the inputs as rounded to T
  std::vector<ref::Q> q_ld, p_ld;
  std::vector<ref::M> m_near;            // nearest rotation of m (the reference of matrix_to_*)
  std::vector<ref::V> axis_ld, v_ld;
  std::vector<LD> angle_ld;
  std::vector<ref::M> eul_near[kNumEuler];
  // Eigen objects
  std::vector<Quat<T>> q, p;
  std::vector<Mat3<T>> m, meul[kNumEuler];
  std::vector<Vec3<T>> axis, v, eul[kNumEuler];
  std::vector<T> angle;
  // raw arrays: eigrot layout (wxyz, row-major) and Eigen layout (xyzw, column-major)
  std::vector<T> q_w, p_w, q_x, p_x, m_r, m_c, axis_r, angle_r, v_r, eul_r[kNumEuler],
      meul_r[kNumEuler], meul_c[kNumEuler];

  Data() {
    std::mt19937_64 g(20261217);
    std::normal_distribution<double> nd;
    std::uniform_real_distribution<double> ud(0, 1);
    auto rq = [&] {
      ref::Q a{nd(g), nd(g), nd(g), nd(g)};
      return ref::normalize(a);
    };
    auto round_q = [](const ref::Q& a) { return Quat<T>(T(a.w), T(a.x), T(a.y), T(a.z)); };
    auto back_q = [](const Quat<T>& a) { return ref::Q{a.w(), a.x(), a.y(), a.z()}; };
    auto round_m = [](const ref::M& a) {
      Mat3<T> r;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = T(a.m[i][j]);
      return r;
    };
    auto back_m = [](const Mat3<T>& a) {
      ref::M r;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r.m[i][j] = a(i, j);
      return r;
    };
    for (int n = 0; n < N; ++n) {
      q.push_back(round_q(rq()));
      p.push_back(round_q(rq()));
      q_ld.push_back(back_q(q.back()));
      p_ld.push_back(back_q(p.back()));
      m.push_back(round_m(ref::matrix(rq())));
      m_near.push_back(ref::nearest_rotation(back_m(m.back())));
      ref::V u{{nd(g), nd(g), nd(g)}};
      const LD un = std::sqrt(u.v[0] * u.v[0] + u.v[1] * u.v[1] + u.v[2] * u.v[2]);
      axis.emplace_back(T(u.v[0] / un), T(u.v[1] / un), T(u.v[2] / un));
      axis_ld.push_back({{axis.back()[0], axis.back()[1], axis.back()[2]}});
      angle.push_back(T(M_PI * ud(g)));
      angle_ld.push_back(angle.back());
      ref::V w{{nd(g), nd(g), nd(g)}};  // unit vectors (errors relative to |v|)
      const LD wn = std::sqrt(w.v[0] * w.v[0] + w.v[1] * w.v[1] + w.v[2] * w.v[2]);
      v.emplace_back(T(w.v[0] / wn), T(w.v[1] / wn), T(w.v[2] / wn));
      v_ld.push_back({{v.back()[0], v.back()[1], v.back()[2]}});
      for (int e = 0; e < kNumEuler; ++e) {
        const EulerCase& c = kEuler[e];
        const bool proper = c.i == c.k;
        LD a0 = M_PI * (2 * ud(g) - 1), a2 = M_PI * (2 * ud(g) - 1), a1;
        if (c.near_lock) {
          const LD d = std::pow(10.0L, -12 + 9 * ud(g));
          const bool hi = ud(g) < 0.5;
          a1 = proper ? (hi ? M_PI - d : d) : (hi ? M_PI / 2 - d : -M_PI / 2 + d);
        } else {
          a1 = proper ? M_PI * ud(g) : M_PI * (ud(g) - 0.5);
        }
        eul[e].emplace_back(T(a0), T(a1), T(a2));
        meul[e].push_back(round_m(ref::euler(c.i, c.j, c.k, a0, a1, a2)));
        eul_near[e].push_back(ref::nearest_rotation(back_m(meul[e].back())));
      }
    }
    for (int n = 0; n < N; ++n) {
      const Quat<T>& a = q[n];
      const Quat<T>& b = p[n];
      for (T x : {a.w(), a.x(), a.y(), a.z()}) q_w.push_back(x);
      for (T x : {b.w(), b.x(), b.y(), b.z()}) p_w.push_back(x);
      for (T x : {a.x(), a.y(), a.z(), a.w()}) q_x.push_back(x);
      for (T x : {b.x(), b.y(), b.z(), b.w()}) p_x.push_back(x);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m_r.push_back(m[n](i, j)), m_c.push_back(m[n](j, i));
      for (int i = 0; i < 3; ++i) axis_r.push_back(axis[n][i]), v_r.push_back(v[n][i]);
      angle_r.push_back(angle[n]);
      for (int e = 0; e < kNumEuler; ++e) {
        for (int i = 0; i < 3; ++i) eul_r[e].push_back(eul[e][n][i]);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            meul_r[e].push_back(meul[e][n](i, j)), meul_c[e].push_back(meul[e][n](j, i));
      }
    }
  }
};

// ---------------------------------------------------------------- errors
template <class T>
LD mat_err(const T* out, bool row_major, const ref::M& r) {
  LD e = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const LD x = row_major ? out[3 * i + j] : out[3 * j + i];
      e = std::max(e, std::fabs(x - r.m[i][j]));
    }
  return e;
}
/// q and -q are the same rotation: the smaller distance of the two.
LD quat_err(const ref::Q& a, const ref::Q& r) {
  LD e1 = 0, e2 = 0;
  const LD av[4] = {a.w, a.x, a.y, a.z}, rv[4] = {r.w, r.x, r.y, r.z};
  for (int k = 0; k < 4; ++k) e1 = std::max(e1, std::fabs(av[k] - rv[k])), e2 = std::max(e2, std::fabs(av[k] + rv[k]));
  return std::min(e1, e2);
}
LD vec_err(const LD* a, const ref::V& r) {
  LD e = 0;
  for (int k = 0; k < 3; ++k) e = std::max(e, std::fabs(a[k] - r.v[k]));
  return e;
}
/// Axis-angle: max of the angle error and the axis error (the axis up to sign
/// at a half turn, where both are right).
LD aa_err(const LD* axis, LD angle, const ref::V& ra, LD rangle) {
  LD e = vec_err(axis, ra);
  if (rangle > M_PI - 1e-6) {
    const LD neg[3] = {-axis[0], -axis[1], -axis[2]};
    e = std::min(e, vec_err(neg, ra));
  }
  return std::max(e, std::fabs(angle - rangle));
}

// ---------------------------------------------------------------- timing
template <class F>
__attribute__((noinline)) void run_loop(F& f, int k) {
  for (int r = 0; r < k; ++r) {
    f();
    asm volatile("" ::: "memory");
  }
}

struct Candidate {
  std::function<void(int)> run;  // run(k): the loop over N, k times
};

struct Timing {
  double min_ns = 0, med_ns = 0;
};

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<Timing> time_round_robin(const std::vector<Candidate>& cs, int rounds) {
  std::vector<int> k(cs.size(), 1);
  // calibrate: >= 0.1 ms per measurement (short windows: on a loaded machine
  // most of them fit in one time slice undisturbed)
  for (std::size_t c = 0; c < cs.size(); ++c) {
    for (;;) {
      const double t0 = now_s();
      cs[c].run(k[c]);
      if (now_s() - t0 >= 1e-4) break;
      k[c] *= 2;
    }
  }
  std::vector<std::vector<double>> t(cs.size());
  for (int r = 0; r < rounds; ++r)
    for (std::size_t c = 0; c < cs.size(); ++c) {
      const double t0 = now_s();
      cs[c].run(k[c]);
      t[c].push_back((now_s() - t0) / (double(k[c]) * N) * 1e9);
    }
  std::vector<Timing> out;
  for (auto& v : t) {
    std::sort(v.begin(), v.end());
    out.push_back({v.front(), v[v.size() / 2]});
  }
  return out;
}

// ---------------------------------------------------------------- operations
struct Row {
  std::string op, dtype;
  Timing single_e, single_E, batch_e, batch_E;
  double err_e = 0, err_E = 0;
  long mismatches = 0;  // eigrot batch != single (bit for bit)
};

/// One operation: four candidates (eigrot / Eigen x single / batch), and
/// after running each once, the errors (from the single outputs; the batch
/// outputs are compared with them bit for bit).
struct Op {
  std::string name;
  Candidate se, sE, be, bE;
  std::function<double()> err_e, err_E;
  std::function<long()> mismatches;
};

template <class T>
struct Outputs {
  std::vector<Mat3<T>> m = std::vector<Mat3<T>>(N);
  std::vector<Quat<T>> q = std::vector<Quat<T>>(N);
  std::vector<Vec3<T>> v = std::vector<Vec3<T>>(N);
  std::vector<T> a = std::vector<T>(N);
  std::vector<T> raw = std::vector<T>(9 * N), raw2 = std::vector<T>(N);
};

template <class T>
Candidate loop(std::function<void()> body) {
  return {[body](int k) { run_loop(body, k); }};
}

template <class T>
long bit_diff(const T* a, const T* b, std::size_t n) {
  long c = 0;
  for (std::size_t i = 0; i < n; ++i) c += std::memcmp(a + i, b + i, sizeof(T)) != 0;
  return c;
}

template <class T>
std::vector<Op> make_ops(Data<T>& d, Outputs<T>& oe, Outputs<T>& oE, Outputs<T>& be, Outputs<T>& bE) {
  namespace B = eigrot::batch;
  using Map3 = Eigen::Map<const Mat3<T>>;
  using MapV = Eigen::Map<const Vec3<T>>;
  using MapQ = Eigen::Map<const Quat<T>>;
  std::vector<Op> ops;
  auto to_ld_q = [](const Quat<T>& a) { return ref::Q{a.w(), a.x(), a.y(), a.z()}; };

  // quat -> matrix
  {
    Op o;
    o.name = "quat_to_matrix";
    o.se = loop<T>([&] { for (int i = 0; i < N; ++i) oe.m[i] = eigrot::quat_to_matrix(d.q[i]); });
    o.sE = loop<T>([&] { for (int i = 0; i < N; ++i) oE.m[i] = d.q[i].toRotationMatrix(); });
    o.be = loop<T>([&] { B::quat_to_matrix(d.q_w.data(), be.raw.data(), N); });
    o.bE = loop<T>([&] {
      for (int i = 0; i < N; ++i)
        Eigen::Map<Mat3<T>>(bE.raw.data() + 9 * i) = MapQ(d.q_x.data() + 4 * i).toRotationMatrix();
    });
    auto err = [&d](Outputs<T>& o) {
      LD e = 0;
      for (int i = 0; i < N; ++i) e = std::max(e, mat_err(o.m[i].data(), false, ref::matrix(d.q_ld[i])));
      return double(e);
    };
    o.err_e = [&, err] { return err(oe); };
    o.err_E = [&, err] { return err(oE); };
    o.mismatches = [&] {
      long c = 0;
      for (int i = 0; i < N; ++i) {
        Eigen::Matrix<T, 3, 3, Eigen::RowMajor> r = oe.m[i];
        c += bit_diff(r.data(), be.raw.data() + 9 * i, 9);
      }
      return c;
    };
    ops.push_back(o);
  }
  // matrix -> quat
  {
    Op o;
    o.name = "matrix_to_quat";
    o.se = loop<T>([&] { for (int i = 0; i < N; ++i) oe.q[i] = eigrot::matrix_to_quat(d.m[i]); });
    o.sE = loop<T>([&] { for (int i = 0; i < N; ++i) oE.q[i] = Quat<T>(d.m[i]); });
    o.be = loop<T>([&] { B::matrix_to_quat(d.m_r.data(), be.raw.data(), N, false); });
    o.bE = loop<T>([&] {
      for (int i = 0; i < N; ++i)
        Eigen::Map<Quat<T>>(bE.raw.data() + 4 * i) = Quat<T>(Map3(d.m_c.data() + 9 * i));
    });
    auto err = [&d, to_ld_q](Outputs<T>& o) {
      LD e = 0;
      for (int i = 0; i < N; ++i) e = std::max(e, quat_err(to_ld_q(o.q[i]), ref::quat_of(d.m_near[i])));
      return double(e);
    };
    o.err_e = [&, err] { return err(oe); };
    o.err_E = [&, err] { return err(oE); };
    o.mismatches = [&] {
      long c = 0;
      for (int i = 0; i < N; ++i) {
        const T w[4] = {oe.q[i].w(), oe.q[i].x(), oe.q[i].y(), oe.q[i].z()};
        c += bit_diff(w, be.raw.data() + 4 * i, 4);
      }
      return c;
    };
    ops.push_back(o);
  }
  // axis-angle -> matrix
  {
    Op o;
    o.name = "axis_angle_to_matrix";
    o.se = loop<T>([&] { for (int i = 0; i < N; ++i) oe.m[i] = eigrot::axis_angle_to_matrix(d.axis[i], d.angle[i]); });
    o.sE = loop<T>([&] {
      for (int i = 0; i < N; ++i) oE.m[i] = Eigen::AngleAxis<T>(d.angle[i], d.axis[i]).toRotationMatrix();
    });
    o.be = loop<T>([&] { B::axis_angle_to_matrix(d.axis_r.data(), 3, d.angle_r.data(), 1, be.raw.data(), N); });
    o.bE = loop<T>([&] {
      for (int i = 0; i < N; ++i)
        Eigen::Map<Mat3<T>>(bE.raw.data() + 9 * i) =
            Eigen::AngleAxis<T>(d.angle_r[i], MapV(d.axis_r.data() + 3 * i)).toRotationMatrix();
    });
    auto err = [&d](Outputs<T>& o) {
      LD e = 0;
      for (int i = 0; i < N; ++i)
        e = std::max(e, mat_err(o.m[i].data(), false, ref::matrix(ref::quat_of_axis_angle(d.axis_ld[i], d.angle_ld[i]))));
      return double(e);
    };
    o.err_e = [&, err] { return err(oe); };
    o.err_E = [&, err] { return err(oE); };
    o.mismatches = [&] {
      long c = 0;
      for (int i = 0; i < N; ++i) {
        Eigen::Matrix<T, 3, 3, Eigen::RowMajor> r = oe.m[i];
        c += bit_diff(r.data(), be.raw.data() + 9 * i, 9);
      }
      return c;
    };
    ops.push_back(o);
  }
  // matrix -> axis-angle
  {
    Op o;
    o.name = "matrix_to_axis_angle";
    o.se = loop<T>([&] { for (int i = 0; i < N; ++i) eigrot::matrix_to_axis_angle(d.m[i], oe.v[i], oe.a[i]); });
    o.sE = loop<T>([&] {
      for (int i = 0; i < N; ++i) {
        const Eigen::AngleAxis<T> aa(d.m[i]);
        oE.v[i] = aa.axis(), oE.a[i] = aa.angle();
      }
    });
    o.be = loop<T>([&] { B::matrix_to_axis_angle(d.m_r.data(), be.raw.data(), be.raw2.data(), N, false); });
    o.bE = loop<T>([&] {
      for (int i = 0; i < N; ++i) {
        const Eigen::AngleAxis<T> aa{Map3(d.m_c.data() + 9 * i)};
        Eigen::Map<Vec3<T>>(bE.raw.data() + 3 * i) = aa.axis();
        bE.raw2[i] = aa.angle();
      }
    });
    auto err = [&d](Outputs<T>& o) {
      LD e = 0;
      for (int i = 0; i < N; ++i) {
        ref::V ra;
        LD rang;
        ref::axis_angle_of(ref::quat_of(d.m_near[i]), ra, rang);
        const LD ax[3] = {o.v[i][0], o.v[i][1], o.v[i][2]};
        e = std::max(e, aa_err(ax, o.a[i], ra, rang));
      }
      return double(e);
    };
    o.err_e = [&, err] { return err(oe); };
    o.err_E = [&, err] { return err(oE); };
    o.mismatches = [&] {
      long c = 0;
      for (int i = 0; i < N; ++i) c += bit_diff(oe.v[i].data(), be.raw.data() + 3 * i, 3) + bit_diff(&oe.a[i], &be.raw2[i], 1);
      return c;
    };
    ops.push_back(o);
  }
  // axis-angle -> quat
  {
    Op o;
    o.name = "axis_angle_to_quat";
    o.se = loop<T>([&] { for (int i = 0; i < N; ++i) oe.q[i] = eigrot::axis_angle_to_quat(d.axis[i], d.angle[i]); });
    o.sE = loop<T>([&] { for (int i = 0; i < N; ++i) oE.q[i] = Quat<T>(Eigen::AngleAxis<T>(d.angle[i], d.axis[i])); });
    o.be = loop<T>([&] { B::axis_angle_to_quat(d.axis_r.data(), 3, d.angle_r.data(), 1, be.raw.data(), N); });
    o.bE = loop<T>([&] {
      for (int i = 0; i < N; ++i)
        Eigen::Map<Quat<T>>(bE.raw.data() + 4 * i) =
            Quat<T>(Eigen::AngleAxis<T>(d.angle_r[i], MapV(d.axis_r.data() + 3 * i)));
    });
    auto err = [&d, to_ld_q](Outputs<T>& o) {
      LD e = 0;
      for (int i = 0; i < N; ++i)
        e = std::max(e, quat_err(to_ld_q(o.q[i]), ref::quat_of_axis_angle(d.axis_ld[i], d.angle_ld[i])));
      return double(e);
    };
    o.err_e = [&, err] { return err(oe); };
    o.err_E = [&, err] { return err(oE); };
    o.mismatches = [&] {
      long c = 0;
      for (int i = 0; i < N; ++i) {
        const T w[4] = {oe.q[i].w(), oe.q[i].x(), oe.q[i].y(), oe.q[i].z()};
        c += bit_diff(w, be.raw.data() + 4 * i, 4);
      }
      return c;
    };
    ops.push_back(o);
  }
  // quat -> axis-angle
  {
    Op o;
    o.name = "quat_to_axis_angle";
    o.se = loop<T>([&] { for (int i = 0; i < N; ++i) eigrot::quat_to_axis_angle(d.q[i], oe.v[i], oe.a[i]); });
    o.sE = loop<T>([&] {
      for (int i = 0; i < N; ++i) {
        const Eigen::AngleAxis<T> aa(d.q[i]);
        oE.v[i] = aa.axis(), oE.a[i] = aa.angle();
      }
    });
    o.be = loop<T>([&] { B::quat_to_axis_angle(d.q_w.data(), be.raw.data(), be.raw2.data(), N); });
    o.bE = loop<T>([&] {
      for (int i = 0; i < N; ++i) {
        const Eigen::AngleAxis<T> aa{MapQ(d.q_x.data() + 4 * i)};
        Eigen::Map<Vec3<T>>(bE.raw.data() + 3 * i) = aa.axis();
        bE.raw2[i] = aa.angle();
      }
    });
    auto err = [&d](Outputs<T>& o) {
      LD e = 0;
      for (int i = 0; i < N; ++i) {
        ref::V ra;
        LD rang;
        ref::axis_angle_of(d.q_ld[i], ra, rang);
        const LD ax[3] = {o.v[i][0], o.v[i][1], o.v[i][2]};
        e = std::max(e, aa_err(ax, o.a[i], ra, rang));
      }
      return double(e);
    };
    o.err_e = [&, err] { return err(oe); };
    o.err_E = [&, err] { return err(oE); };
    o.mismatches = [&] {
      long c = 0;
      for (int i = 0; i < N; ++i) c += bit_diff(oe.v[i].data(), be.raw.data() + 3 * i, 3) + bit_diff(&oe.a[i], &be.raw2[i], 1);
      return c;
    };
    ops.push_back(o);
  }
  // Hamilton product
  {
    Op o;
    o.name = "quat_multiply";
    o.se = loop<T>([&] { for (int i = 0; i < N; ++i) oe.q[i] = eigrot::quat_multiply(d.p[i], d.q[i]); });
    o.sE = loop<T>([&] { for (int i = 0; i < N; ++i) oE.q[i] = d.p[i] * d.q[i]; });
    o.be = loop<T>([&] { B::quat_multiply(d.p_w.data(), 4, d.q_w.data(), 4, be.raw.data(), N); });
    o.bE = loop<T>([&] {
      for (int i = 0; i < N; ++i)
        Eigen::Map<Quat<T>>(bE.raw.data() + 4 * i) = MapQ(d.p_x.data() + 4 * i) * MapQ(d.q_x.data() + 4 * i);
    });
    auto err = [&d, to_ld_q](Outputs<T>& o) {
      LD e = 0;
      for (int i = 0; i < N; ++i) {
        const ref::Q r = ref::mul(d.p_ld[i], d.q_ld[i]), a = to_ld_q(o.q[i]);
        e = std::max({e, std::fabs(a.w - r.w), std::fabs(a.x - r.x), std::fabs(a.y - r.y), std::fabs(a.z - r.z)});
      }
      return double(e);
    };
    o.err_e = [&, err] { return err(oe); };
    o.err_E = [&, err] { return err(oE); };
    o.mismatches = [&] {
      long c = 0;
      for (int i = 0; i < N; ++i) {
        const T w[4] = {oe.q[i].w(), oe.q[i].x(), oe.q[i].y(), oe.q[i].z()};
        c += bit_diff(w, be.raw.data() + 4 * i, 4);
      }
      return c;
    };
    ops.push_back(o);
  }
  // rotate a vector
  {
    Op o;
    o.name = "quat_rotate";
    o.se = loop<T>([&] { for (int i = 0; i < N; ++i) oe.v[i] = eigrot::quat_rotate(d.q[i], d.v[i]); });
    o.sE = loop<T>([&] { for (int i = 0; i < N; ++i) oE.v[i] = d.q[i] * d.v[i]; });
    o.be = loop<T>([&] { B::quat_rotate(d.q_w.data(), 4, d.v_r.data(), 3, be.raw.data(), N); });
    o.bE = loop<T>([&] {
      for (int i = 0; i < N; ++i)
        Eigen::Map<Vec3<T>>(bE.raw.data() + 3 * i) = MapQ(d.q_x.data() + 4 * i) * MapV(d.v_r.data() + 3 * i);
    });
    auto err = [&d](Outputs<T>& o) {
      LD e = 0;
      for (int i = 0; i < N; ++i) {
        const LD a[3] = {o.v[i][0], o.v[i][1], o.v[i][2]};
        e = std::max(e, vec_err(a, ref::rotate(d.q_ld[i], d.v_ld[i])));
      }
      return double(e);
    };
    o.err_e = [&, err] { return err(oe); };
    o.err_E = [&, err] { return err(oE); };
    o.mismatches = [&] {
      long c = 0;
      for (int i = 0; i < N; ++i) c += bit_diff(oe.v[i].data(), be.raw.data() + 3 * i, 3);
      return c;
    };
    ops.push_back(o);
  }
  // Euler angles
  for (int e = 0; e < kNumEuler; ++e) {
    const EulerCase c = kEuler[e];
    const eigrot::EulerSequence seq = *eigrot::parse_sequence(c.name);
    const std::string tag = std::string("[") + c.name + (c.near_lock ? ", near lock]" : "]");
    if (!c.near_lock) {
      Op o;
      o.name = "euler_to_matrix" + tag;
      o.se = loop<T>([&, seq, e] { for (int i = 0; i < N; ++i) oe.m[i] = eigrot::euler_to_matrix(d.eul[e][i], seq); });
      o.sE = loop<T>([&, c, e] {
        for (int i = 0; i < N; ++i) {
          const Vec3<T>& a = d.eul[e][i];
          oE.m[i] = (Eigen::AngleAxis<T>(a[0], Vec3<T>::Unit(c.i)) * Eigen::AngleAxis<T>(a[1], Vec3<T>::Unit(c.j)) *
                     Eigen::AngleAxis<T>(a[2], Vec3<T>::Unit(c.k)))
                        .toRotationMatrix();
        }
      });
      o.be = loop<T>([&, seq, e] { B::euler_to_matrix(d.eul_r[e].data(), be.raw.data(), N, seq, false); });
      o.bE = loop<T>([&, c, e] {
        for (int i = 0; i < N; ++i) {
          const T* a = d.eul_r[e].data() + 3 * i;
          Eigen::Map<Mat3<T>>(bE.raw.data() + 9 * i) =
              (Eigen::AngleAxis<T>(a[0], Vec3<T>::Unit(c.i)) * Eigen::AngleAxis<T>(a[1], Vec3<T>::Unit(c.j)) *
               Eigen::AngleAxis<T>(a[2], Vec3<T>::Unit(c.k)))
                  .toRotationMatrix();
        }
      });
      auto err = [&d, c, e](Outputs<T>& o) {
        LD m = 0;
        for (int i = 0; i < N; ++i) {
          const Vec3<T>& a = d.eul[e][i];
          m = std::max(m, mat_err(o.m[i].data(), false, ref::euler(c.i, c.j, c.k, a[0], a[1], a[2])));
        }
        return double(m);
      };
      o.err_e = [&, err] { return err(oe); };
      o.err_E = [&, err] { return err(oE); };
      o.mismatches = [&] {
        long n = 0;
        for (int i = 0; i < N; ++i) {
          Eigen::Matrix<T, 3, 3, Eigen::RowMajor> r = oe.m[i];
          n += bit_diff(r.data(), be.raw.data() + 9 * i, 9);
        }
        return n;
      };
      ops.push_back(o);
    }
    {
      Op o;
      o.name = "matrix_to_euler" + tag;
      o.se = loop<T>([&, seq, e] { for (int i = 0; i < N; ++i) oe.v[i] = eigrot::matrix_to_euler(d.meul[e][i], seq); });
      o.sE = loop<T>([&, c, e] { for (int i = 0; i < N; ++i) oE.v[i] = d.meul[e][i].eulerAngles(c.i, c.j, c.k); });
      o.be = loop<T>([&, seq, e] {
        eigrot::BatchStatus g;
        B::matrix_to_euler(d.meul_r[e].data(), be.raw.data(), N, seq, false, false, eigrot::gimbal_atol<T>, g);
      });
      o.bE = loop<T>([&, c, e] {
        for (int i = 0; i < N; ++i)
          Eigen::Map<Vec3<T>>(bE.raw.data() + 3 * i) = Map3(d.meul_c[e].data() + 9 * i).eulerAngles(c.i, c.j, c.k);
      });
      // Eigen's ranges differ from eigrot's: compare as rotations (the matrix of
      // the returned angles, in long double, against the nearest rotation of M).
      auto err = [&d, c, e](Outputs<T>& o) {
        LD m = 0;
        for (int i = 0; i < N; ++i) {
          const Vec3<T>& a = o.v[i];
          const ref::M r = ref::euler(c.i, c.j, c.k, a[0], a[1], a[2]);
          m = std::max(m, mat_err(&r.m[0][0], true, d.eul_near[e][i]));
        }
        return double(m);
      };
      o.err_e = [&, err] { return err(oe); };
      o.err_E = [&, err] { return err(oE); };
      o.mismatches = [&] {
        long n = 0;
        for (int i = 0; i < N; ++i) n += bit_diff(oe.v[i].data(), be.raw.data() + 3 * i, 3);
        return n;
      };
      ops.push_back(o);
    }
  }
  return ops;
}

template <class T>
void run_all(const char* dtype, int rounds, const std::string& only, long iters, std::vector<Row>& rows) {
  const std::string tail = std::string(":") + dtype;
  if (!only.empty() && (only.size() < tail.size() || only.compare(only.size() - tail.size(), tail.size(), tail) != 0))
    return;  // --only for the other dtype: do not even build this one's inputs
  static Data<T> d;
  static Outputs<T> oe, oE, be, bE;
  std::vector<Op> ops = make_ops(d, oe, oE, be, bE);
  for (Op& o : ops) {
    if (!only.empty()) {  // OP:IMPL:MODE, IMPL eigrot|eigen, MODE single|batch
      for (const char* impl : {"eigrot", "eigen"})
        for (const char* mode : {"single", "batch"}) {
          if (only != o.name + ":" + impl + ":" + mode + ":" + dtype) continue;
          Candidate& c = std::strcmp(impl, "eigrot") == 0 ? (mode[0] == 's' ? o.se : o.be)
                                                          : (mode[0] == 's' ? o.sE : o.bE);
          c.run(int(iters));
          std::printf("ran %s %ld times over %d inputs\n", only.c_str(), iters, N);
        }
      continue;
    }
    for (Candidate* c : {&o.se, &o.sE, &o.be, &o.bE}) c->run(1);
    Row r;
    r.op = o.name;
    r.dtype = dtype;
    r.err_e = o.err_e();
    r.err_E = o.err_E();
    r.mismatches = o.mismatches();
    const std::vector<Timing> t = time_round_robin({o.se, o.sE, o.be, o.bE}, rounds);
    r.single_e = t[0], r.single_E = t[1], r.batch_e = t[2], r.batch_E = t[3];
    std::fprintf(stderr, "%-28s %s  single %.2f / %.2f ns  batch %.2f / %.2f ns  err %.2g / %.2g\n", r.op.c_str(),
                 dtype, r.single_e.min_ns, r.single_E.min_ns, r.batch_e.min_ns, r.batch_E.min_ns, r.err_e, r.err_E);
    rows.push_back(r);
  }
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = "benchmarks/results", only;
  int rounds = 201;
  long iters = 100;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--out" && a + 1 < argc) out_dir = argv[++a];
    else if (s == "--rounds" && a + 1 < argc) rounds = std::atoi(argv[++a]);
    else if (s == "--only" && a + 1 < argc) only = argv[++a];
    else if (s == "--iters" && a + 1 < argc) iters = std::atol(argv[++a]);
    else {
      std::fprintf(stderr, "usage: %s [--out DIR] [--rounds R] [--only OP:IMPL:MODE:DTYPE --iters K]\n", argv[0]);
      return 2;
    }
  }
  std::vector<Row> rows;
  run_all<double>("float64", rounds, only, iters, rows);
  run_all<float>("float32", rounds, only, iters, rows);
  if (!only.empty()) return 0;

#ifdef EIGROT_BENCH_PLAIN
  const std::string stem = "eigen_compare_plain", flags = "-O3 -DNDEBUG";
#else
  const std::string stem = "eigen_compare", flags = "-O3 -DNDEBUG -fno-math-errno -fno-trapping-math";
#endif
  std::ostringstream md, js;
  md << "Built with `" << flags << "` (both libraries). eigrot vs Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION
     << ", N = " << N << " rotations in cache, ns per rotation (minimum of " << rounds
     << " round-robin rounds); ratio = eigrot / Eigen (min; median in brackets); max error against a long double"
     << " reference (matrices: max abs entry; quaternions: up to sign; axis-angle: max of angle and axis error;"
     << " Euler extraction: the matrix of the returned angles against the nearest rotation of the input).\n\n";
  md << "| operation | dtype | single eigrot | single Eigen | single ratio | batch eigrot | batch Eigen | batch ratio"
        " | max err eigrot | max err Eigen | batch == single |\n";
  md << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
  js << "{\n  \"flags\": \"" << flags << "\",\n  \"eigen_version\": \"" << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION
     << "\",\n  \"n\": " << N << ",\n  \"rounds\": " << rounds << ",\n  \"rows\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    md << "| " << r.op << " | " << r.dtype << " | " << fmt("%.2f", r.single_e.min_ns) << " | "
       << fmt("%.2f", r.single_E.min_ns) << " | " << fmt("%.2f", r.single_e.min_ns / r.single_E.min_ns) << " ("
       << fmt("%.2f", r.single_e.med_ns / r.single_E.med_ns) << ") | " << fmt("%.2f", r.batch_e.min_ns) << " | "
       << fmt("%.2f", r.batch_E.min_ns) << " | " << fmt("%.2f", r.batch_e.min_ns / r.batch_E.min_ns) << " ("
       << fmt("%.2f", r.batch_e.med_ns / r.batch_E.med_ns) << ") | " << fmt("%.2g", r.err_e) << " | "
       << fmt("%.2g", r.err_E) << " | " << (r.mismatches == 0 ? "yes" : fmt("NO (%.0f values)", double(r.mismatches)))
       << " |\n";
    js << "    {\"op\": \"" << r.op << "\", \"dtype\": \"" << r.dtype << "\", \"single_eigrot_ns\": "
       << r.single_e.min_ns << ", \"single_eigen_ns\": " << r.single_E.min_ns
       << ", \"single_eigrot_median_ns\": " << r.single_e.med_ns << ", \"single_eigen_median_ns\": " << r.single_E.med_ns
       << ", \"batch_eigrot_ns\": " << r.batch_e.min_ns << ", \"batch_eigen_ns\": " << r.batch_E.min_ns
       << ", \"batch_eigrot_median_ns\": " << r.batch_e.med_ns << ", \"batch_eigen_median_ns\": " << r.batch_E.med_ns
       << ", \"max_err_eigrot\": " << r.err_e << ", \"max_err_eigen\": " << r.err_E
       << ", \"batch_single_mismatches\": " << r.mismatches << "}" << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  js << "  ]\n}\n";
  std::fputs(md.str().c_str(), stdout);
  std::ofstream(out_dir + "/" + stem + ".md") << md.str();
  std::ofstream(out_dir + "/" + stem + ".json") << js.str();
  std::fprintf(stderr, "wrote %s/%s.md and .json\n", out_dir.c_str(), stem.c_str());
  return 0;
}
