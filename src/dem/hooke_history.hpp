#pragma once
// Spring-dashpot contact with Coulomb friction and tangential history, linear (Hooke): the model
// of LAMMPS `pair_style gran/hooke/history kn kt gn gt mu 1`; the same skeleton with every force
// scaled by the overlap (Hertz–Mindlin) is dem/hertz_history.hpp.
//
// For a pair in contact (r = |del| < Ri + Rj), del = xi - xj, vr = vi - vj,
// meff = mi mj / (mi + mj):
//   ccel = kn (Ri + Rj - r)/r - meff gn (vr.del)/r^2          F_n = ccel del
//   vt   = vr - (vr.del) del / r^2
//   vtr  = vt - ((Ri wi + Rj wj)/r) x del                       (contact slip)
//   s   += vtr dt ; |s| taken ; s -= (s.del/r^2) del            (update flag only)
//   F_t  = -(kt s + meff gt vtr)
//   Coulomb: fn = mu |ccel r|; if |F_t| > fn:
//     s = (fn/|F_t|)(s + meff gt vtr/kt) - meff gt vtr/kt ; F_t *= fn/|F_t|
//     (F_t = 0 when |s| was 0)
//   force on i: F = F_n + F_t (on j: -F); torque on i: -Ri c, on j: -Rj c,
//   with c = (del x F_t)/r.
// A scaled law (GranularHistory<Scaling> with Scaling::unit false) multiplies ccel, and the tangential
// force before the limit, by a factor g of the pair (Hertz: g = sqrt(delta Ri Rj / (Ri + Rj))); the
// Coulomb rescale of s keeps /kt, so the rescaled force still has magnitude fn.
// The arithmetic below is written in LAMMPS's operation order so that results
// agree to the last bit for the same inputs; it is a value type with no
// allocation, I/O or branches, so one definition serves any loop: the
// vectorised CPU pair loop now, a GPU kernel later.
#include <cmath>
#include <cstdint>

#include "core/constants.hpp"

namespace greenpack {

// The contact laws a run can choose (contact.law); dem/contact_law.hpp registers each one's evaluator.
enum class ContactLaw : std::uint8_t { hooke = 0, hertz = 1 };

struct ContactParams {
  ContactLaw law = ContactLaw::hooke;
  double kn = 1.0;
  double kt = 1.0;
  double gamman = 2.0 * 1.4142135623730951;  // critical damping for m = 1
  double gammat = 1.4142135623730951;
  double friction = 0.0;  // mu
  double dt = 0.05;

  // gamma_n for restitution e of a pair of effective mass meff (e = 0: critical).
  static double gamman_for_restitution(double e, double kn, double meff) {
    if (e <= 0.0) return 2.0 * std::sqrt(kn / meff);
    const double le = std::log(e);
    return -2.0 * le * std::sqrt(kn / meff) / std::sqrt(pi * pi + le * le);
  }
  // Its inverse: the restitution that gamma_n gives that pair (0 at or above critical damping).
  static double restitution_for_gamman(double gamman, double kn, double meff) {
    const double gc = 2.0 * std::sqrt(kn / meff);
    return gamman >= gc ? 0.0 : std::exp(-gamman * pi / std::sqrt(gc * gc - gamman * gamman));
  }
};

// One pair as the law sees it: del = xi - xj (minimum image), rsq = |del|^2, the contact
// distance radsum = Ri + Rj, the relative velocity vr = vi - vj, the rolling sum
// rw = Ri wi + Rj wj of the angular velocities, the effective mass, the tangential history s,
// and the radii themselves (read by a scaled law only: a linear law leaves them unread, and an
// optimiser drops their gather).
// gather_pair (dem/pair_gather.hpp) makes it from the particle arrays. D is the arithmetic type:
// double, or a SIMD type whose lanes are pairs (dem/simd_avx512.hpp), with the same operations.
template <class D>
struct PairInputT {
  D delx, dely, delz, rsq;
  D radsum;
  D vr1, vr2, vr3;
  D rw1, rw2, rw3;
  D meff;
  D s1, s2, s3;
  D radi, radj;
};

template <class D>
struct PairResultT {
  using Mask = decltype(D() < D());  // bool for double
  D fx, fy, fz;     // force on i
  D tx, ty, tz;     // c = (del x F_t)/r; torque_i -= Ri c, torque_j -= Rj c
  D s1, s2, s3;     // the updated history
  Mask sliding;     // the Coulomb limit was applied
  Mask exact;       // false: screened out (evaluate<_, true>), evaluate the pair in full
};

using PairInput = PairInputT<double>;
using PairResult = PairResultT<double>;

// the law's one branch-free choice, lane by lane (a SIMD type has its own, found by ADL)
inline double select(bool m, double a, double b) { return m ? a : b; }

// The linear law's scaling: none. Each law's scaling type carries what the rest of the program
// needs to know of the law: its name (contact.law), its LAMMPS pair style (the same five
// coefficients kn kt gamma_n gamma_t mu follow it), a pair's elastic energy, and the tangent
// stiffnesses at an overlap (the continuum references' moduli).
struct HookeScaling {
  static constexpr bool unit = true;
  static constexpr const char* name = "hooke";
  static constexpr const char* lammps_style = "gran/hooke/history";
  // overlap delta, effective radius reff = Ri Rj/(Ri + Rj), history |s|^2
  static double elastic_energy(const ContactParams& p, double delta, double /*reff*/, double ssq) {
    return 0.5 * p.kn * delta * delta + 0.5 * p.kt * ssq;
  }
  static double normal_stiffness(const ContactParams& p, double /*delta*/, double /*reff*/) { return p.kn; }
  static double tangential_stiffness(const ContactParams& p, double /*delta*/, double /*reff*/) { return p.kt; }
  // the factor every force (spring and damping) carries at an overlap: none
  static double scale_at(double /*delta*/, double /*reff*/) { return 1.0; }
};

template <class Scaling>
struct GranularHistory {
  using scaling = Scaling;
  ContactParams p;

  static double effective_mass(double mi, double mj) { return mi * mj / (mi + mj); }

  // Evaluate one touching pair (the caller checked rsq < (Ri+Rj)^2) with
  // history (s1, s2, s3); meff = effective_mass(mi, mj). Branch-free (selects instead of jumps) so that a
  // loop over pairs vectorises; each lane computes exactly the scalar values.
  //
  // Screen = true is the fast path of a pair loop: it leaves out the square root and the four
  // divisions that only the Coulomb limit needs, and returns the result only where the pair is
  // certainly below the limit, |F_t|^2 < mu^2 F_n^2 (1 - 2^-50) with mu F_n normal: there
  // sqrt(|F_t|^2) <= mu F_n however it rounds, so the full evaluation would not slide and gives the
  // same bits. Elsewhere (near or at the limit, NaN) it sets exact = false and the caller
  // evaluates the pair in full from the same input (square roots and divisions are the costliest
  // operations of the law).
  template <bool ShearUpdate, bool Screen = false, class D>
  inline PairResultT<D> evaluate(const PairInputT<D>& in) const {
    using std::fabs;
    using std::sqrt;
    const D delx = in.delx, dely = in.dely, delz = in.delz, rsq = in.rsq;
    const D radsum = in.radsum, vr1 = in.vr1, vr2 = in.vr2, vr3 = in.vr3;
    const D meff = in.meff;
    D s1 = in.s1, s2 = in.s2, s3 = in.s3;
    const D r = sqrt(rsq);
    const D rinv = 1.0 / r;
    const D rsqinv = 1.0 / rsq;

    const D vnnr = vr1 * delx + vr2 * dely + vr3 * delz;
    const D vn1 = delx * vnnr * rsqinv;
    const D vn2 = dely * vnnr * rsqinv;
    const D vn3 = delz * vnnr * rsqinv;
    const D vt1 = vr1 - vn1;
    const D vt2 = vr2 - vn2;
    const D vt3 = vr3 - vn3;

    const D wr1 = in.rw1 * rinv;  // (Ri wi + Rj wj)/r: LAMMPS's order, the sum formed first
    const D wr2 = in.rw2 * rinv;
    const D wr3 = in.rw3 * rinv;

    const D damp = meff * p.gamman * vnnr * rsqinv;
    D ccel = p.kn * (radsum - r) * rinv - damp;
    D g = D(1.0);  // the law's scale factor (1: linear, not applied)
    if constexpr (!Scaling::unit) {
      g = Scaling::factor(in, r);
      ccel = ccel * g;
    }

    const D vtr1 = vt1 - (delz * wr2 - dely * wr3);
    const D vtr2 = vt2 - (delx * wr3 - delz * wr1);
    const D vtr3 = vt3 - (dely * wr1 - delx * wr2);

    if constexpr (ShearUpdate) {
      s1 = s1 + vtr1 * p.dt;
      s2 = s2 + vtr2 * p.dt;
      s3 = s3 + vtr3 * p.dt;
    }
    // |s| only matters as |s| != 0, and sqrt(q) == 0 exactly when q == 0: no square root needed
    const D shrsq = s1 * s1 + s2 * s2 + s3 * s3;
    if constexpr (ShearUpdate) {
      const D rsht = (s1 * delx + s2 * dely + s3 * delz) * rsqinv;
      s1 = s1 - rsht * delx;
      s2 = s2 - rsht * dely;
      s3 = s3 - rsht * delz;
    }

    D fs1 = -(p.kt * s1 + meff * p.gammat * vtr1);
    D fs2 = -(p.kt * s2 + meff * p.gammat * vtr2);
    D fs3 = -(p.kt * s3 + meff * p.gammat * vtr3);
    if constexpr (!Scaling::unit) {  // -g (kt s + meff gt vtr): the negation is exact, so the same bits
      fs1 = fs1 * g;
      fs2 = fs2 * g;
      fs3 = fs3 * g;
    }

    const D fssq = fs1 * fs1 + fs2 * fs2 + fs3 * fs3;
    const D fn = p.friction * fabs(ccel * r);
    PairResultT<D> out;
    out.sliding = fn < fn;  // false in every lane (NaN too)
    if constexpr (Screen) {
      out.exact = (fn > 1e-150) & (fssq < (fn * fn) * (1.0 - 0x1p-50));  // & not &&: no branch in the loop
    } else {
      out.exact = !out.sliding;
      const D fs = sqrt(fssq);
      out.sliding = fs > fn;
      const auto rescale = out.sliding & (shrsq != 0.0);
      const D ratio = fn / fs;
      const D mg = meff * p.gammat;
      s1 = select(rescale, ratio * (s1 + mg * vtr1 / p.kt) - mg * vtr1 / p.kt, s1);
      s2 = select(rescale, ratio * (s2 + mg * vtr2 / p.kt) - mg * vtr2 / p.kt, s2);
      s3 = select(rescale, ratio * (s3 + mg * vtr3 / p.kt) - mg * vtr3 / p.kt, s3);
      fs1 = select(rescale, fs1 * ratio, select(out.sliding, D(0.0), fs1));
      fs2 = select(rescale, fs2 * ratio, select(out.sliding, D(0.0), fs2));
      fs3 = select(rescale, fs3 * ratio, select(out.sliding, D(0.0), fs3));
    }
    out.fx = delx * ccel + fs1;
    out.fy = dely * ccel + fs2;
    out.fz = delz * ccel + fs3;
    out.tx = rinv * (dely * fs3 - delz * fs2);
    out.ty = rinv * (delz * fs1 - delx * fs3);
    out.tz = rinv * (delx * fs2 - dely * fs1);
    out.s1 = s1; out.s2 = s2; out.s3 = s3;
    return out;
  }
};

using HookeHistory = GranularHistory<HookeScaling>;

}  // namespace greenpack
