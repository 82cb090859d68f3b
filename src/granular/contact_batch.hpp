// Contacts side by side: the grain-grain kernel of the most used law (Hooke normal, linear
// history tangential, no or "sds" rolling, no twisting, no cohesion) for kBatchLanes contacts at
// once, one contact per SIMD lane. The scalar kernel (contact_kernel.hpp) runs one contact at a
// time, and its chain of dependent square roots and divisions leaves the vector units idle; here
// every branch is a select and GCC vectorises the loop over the lanes (two doubles a lane group
// with SSE2, four with AVX2: sim/force_passes.cpp compiles the pass for both and picks at run
// time).
//
// The arithmetic is the scalar path's, operation for operation and in the same order (the
// kinematics of force_passes.cpp's pair_rows, contact_kernel, the history spring of
// tangential_spring.hpp), so that the two give bit-identical forces, couples and histories
// without fused multiply-adds (tests/unit/test_contact_batch.cpp holds them to that). A change
// to one of those sub-models must be made here too, or the law dropped from kBatchable.
#pragma once

#include <cmath>
#include <type_traits>

#include "contact_kernel.hpp"

namespace regolith {

// Whether the batched kernel serves `Law`.
template <class Law>
inline constexpr bool kBatchable =
    std::is_same_v<typename Law::Normal, HookeNormal>&&
        std::is_same_v<typename Law::Tangential, LinearHistoryTangential> &&
    (std::is_same_v<typename Law::Rolling, NoRolling> ||
     std::is_same_v<typename Law::Rolling, SdsRolling>)&&std::
        is_same_v<typename Law::Twisting, NoTwisting>&& std::is_same_v<typename Law::Cohesion,
                                                                       NoCohesion>;

inline constexpr int kBatchLanes = 8;

// One batch, structure of arrays: the inputs a pair pass gathers for each lane, the kernel's
// outputs, and the history in and out.
struct ContactBatch {
  using Lanes = double[kBatchLanes];
  // in: x_j - x_i (nearest image), |d|^2, radii, v_j - v_i, spins, 1/m_i + 1/m_j
  alignas(64) Lanes dx, dy, dz, dist2, ri, rj, vx, vy, vz;
  alignas(64) Lanes wix, wiy, wiz, wjx, wjy, wjz, inv_mass;
  // in: the pair's parameters (PairParams)
  alignas(64) Lanes k_n, damp_n, k_t, damp_t, mu_s, k_r, damp_r, mu_r;
  // in and out: the history (tangential spring, rolling spring, closing speed)
  alignas(64) Lanes tx, ty, tz, rx, ry, rz, closing;
  // out: the force on i; the torques on i and j (lever times n x F, plus or minus the couple);
  // the overlap; 1 if touching within the step
  alignas(64) Lanes fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz, overlap, touching;
};

namespace batch_detail {

// overlap_in_interval (contact_law.hpp) without branches
inline void overlap_in_interval(double x, double u, double half_dt, double& fraction,
                                double& x_mid) {
  const double reach = std::abs(u) * half_dt;
  const double s_edge = -x / (u == 0.0 ? 1.0 : u);
  const double s0 = u > 0 ? s_edge : -half_dt, s1 = u > 0 ? half_dt : s_edge;
  const double f = (s1 - s0) / (2.0 * half_dt), m = x + u * 0.5 * (s0 + s1);
  fraction = x >= reach ? 1.0 : (x <= -reach ? 0.0 : f);
  x_mid = x >= reach ? x : (x <= -reach ? 0.0 : m);
}

// history_spring_force (tangential_spring.hpp) without branches: the spring (sx, sy, sz) turned
// into the plane of n, advanced by u dt, capped at `limit`; returns F in (fx, fy, fz)
inline void history_spring(double& sx, double& sy, double& sz, double nx, double ny, double nz,
                           double ux, double uy, double uz, double k, double c, double limit,
                           double dt, double& fx, double& fy, double& fz) {
  const double s_len2 = sx * sx + sy * sy + sz * sz;
  const double sn = sx * nx + sy * ny + sz * nz;
  const double px = sx - sn * nx, py = sy - sn * ny, pz = sz - sn * nz;
  const double new_len2 = px * px + py * py + pz * pz;
  const double ratio = s_len2 / (new_len2 > 0.0 ? new_len2 : 1.0);
  const double scale = std::sqrt(new_len2 > 0.0 ? ratio : 1.0);
  const bool turned = s_len2 > 0.0, rescaled = turned & (new_len2 > 0.0);
  double ax = turned ? (rescaled ? px * scale : px) : sx;
  double ay = turned ? (rescaled ? py * scale : py) : sy;
  double az = turned ? (rescaled ? pz * scale : pz) : sz;
  ax += ux * dt;
  ay += uy * dt;
  az += uz * dt;
  double gx = k * ax + c * ux, gy = k * ay + c * uy, gz = k * az + c * uz;
  const double g_len2 = gx * gx + gy * gy + gz * gz;
  const bool slip = g_len2 > limit * limit;
  const double cap = limit / std::sqrt(slip ? g_len2 : 1.0);
  gx = slip ? gx * cap : gx;
  gy = slip ? gy * cap : gy;
  gz = slip ? gz * cap : gz;
  const double qx = (gx - c * ux) / k, qy = (gy - c * uy) / k, qz = (gz - c * uz) / k;
  sx = slip ? qx : ax;
  sy = slip ? qy : ay;
  sz = slip ? qz : az;
  fx = gx;
  fy = gy;
  fz = gz;
}

}  // namespace batch_detail

// The lanes [0, kBatchLanes) of `b`: kinematics, normal force resolved within the step, the
// tangential spring and (kRolling) the rolling spring, the torques. With kOnePair every lane's
// pair has the parameters `one` (a single material: the batch's parameter lanes are not read),
// else each lane's are in the batch. A lane that does not touch within the step (touching = 0)
// has meaningless outputs and history: the caller resets it.
template <bool kRolling, bool kOnePair>
inline void batch_kernel(ContactBatch& b, const PairParams& one, double dt) {
  namespace d = batch_detail;
  const double half_dt = 0.5 * dt;
#pragma omp simd
  for (int l = 0; l < kBatchLanes; ++l) {
    const double k_n = kOnePair ? one.k_n : b.k_n[l], damp_n = kOnePair ? one.damp_n : b.damp_n[l];
    const double k_t = kOnePair ? one.k_t : b.k_t[l], damp_t = kOnePair ? one.damp_t : b.damp_t[l];
    const double mu_s = kOnePair ? one.mu_s : b.mu_s[l];
    const double k_r = kOnePair ? one.k_r : b.k_r[l], damp_r = kOnePair ? one.damp_r : b.damp_r[l];
    const double mu_r = kOnePair ? one.mu_r : b.mu_r[l];
    // kinematics (force_passes.cpp, pair_rows): contact point halfway through the overlap
    const double dist = std::sqrt(b.dist2[l]);
    const double overlap = (b.ri[l] + b.rj[l]) - dist;
    const double inv_dist = 1.0 / dist;
    const double nx = b.dx[l] * inv_dist, ny = b.dy[l] * inv_dist, nz = b.dz[l] * inv_dist;
    const double li = b.ri[l] - 0.5 * overlap, lj = b.rj[l] - 0.5 * overlap;
    const double ax = lj * b.wjx[l] + li * b.wix[l], ay = lj * b.wjy[l] + li * b.wiy[l],
                 az = lj * b.wjz[l] + li * b.wiz[l];
    const double rvx = b.vx[l] - (ay * nz - az * ny), rvy = b.vy[l] - (az * nx - ax * nz),
                 rvz = b.vz[l] - (ax * ny - ay * nx);
    const double inv_mu = b.inv_mass[l];
    const double sqrt_mu = std::sqrt(1.0 / inv_mu);
    // contact_kernel: the normal force over the contact part of the step
    const double un = rvx * nx + rvy * ny + rvz * nz;
    const double utx = rvx - un * nx, uty = rvy - un * ny, utz = rvz - un * nz;
    const double u_half = -un;
    double frac, x_mid;
    d::overlap_in_interval(overlap, u_half, half_dt, frac, x_mid);
    const double closing = b.closing[l];
    const double c_per_mu = damp_n * sqrt_mu * inv_mu;
    const double du =
        0.5 * (u_half - closing) * (1.0 - c_per_mu * dt) - half_dt * dt * k_n * inv_mu * u_half;
    const double u = closing == closing ? u_half + du : u_half;
    double frac_u, x_u;
    d::overlap_in_interval(overlap, u, half_dt, frac_u, x_u);
    const double fn_u = frac_u * (k_n * x_u + damp_n * sqrt_mu * u);
    const double fn = frac_u > 0.0 ? fn_u : 0.0;
    const double load = std::abs(fn);
    double fx = -fn * nx, fy = -fn * ny, fz = -fn * nz;
    double gx, gy, gz;
    d::history_spring(b.tx[l], b.ty[l], b.tz[l], nx, ny, nz, utx, uty, utz, k_t, damp_t * sqrt_mu,
                      mu_s * load, dt, gx, gy, gz);
    fx += gx;
    fy += gy;
    fz += gz;
    double cx = 0.0, cy = 0.0, cz = 0.0;
    if constexpr (kRolling) {
      // SdsRolling: v_roll = -R_eff (w_i - w_j) x n, couple R_eff n x F_r
      const double reff = li * lj / (li + lj);
      const double sx = b.wix[l] - b.wjx[l], sy = b.wiy[l] - b.wjy[l], sz = b.wiz[l] - b.wjz[l];
      const double vrx = -reff * (sy * nz - sz * ny), vry = -reff * (sz * nx - sx * nz),
                   vrz = -reff * (sx * ny - sy * nx);
      double hx, hy, hz;
      d::history_spring(b.rx[l], b.ry[l], b.rz[l], nx, ny, nz, vrx, vry, vrz, k_r, damp_r * sqrt_mu,
                        mu_r * load, dt, hx, hy, hz);
      cx += reff * (ny * hz - nz * hy);
      cy += reff * (nz * hx - nx * hz);
      cz += reff * (nx * hy - ny * hx);
    }
    // the torques of pair_rows: l n x F plus or minus the couple
    const double mx = ny * fz - nz * fy, my = nz * fx - nx * fz, mz = nx * fy - ny * fx;
    b.fx[l] = fx;
    b.fy[l] = fy;
    b.fz[l] = fz;
    b.tix[l] = li * mx + cx;
    b.tiy[l] = li * my + cy;
    b.tiz[l] = li * mz + cz;
    b.tjx[l] = lj * mx - cx;
    b.tjy[l] = lj * my - cy;
    b.tjz[l] = lj * mz - cz;
    b.overlap[l] = overlap;
    b.touching[l] = frac > 0.0 ? 1.0 : 0.0;
    b.closing[l] = u_half;
  }
}

}  // namespace regolith
