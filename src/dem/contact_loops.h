#pragma once
// The contact loops of DemSolver and the pieces of contact physics that more than one of its
// files runs: the force loops (dem_solver.cpp) and the contact output (contact_output.cpp),
// which recomputes the contacts of the last force evaluation through these same functions.
// Included only by DemSolver's own .cpp files (its private members are defined here).
#include "dem/dem_solver.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::dem {

namespace detail {
// c = a × b
inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// The velocity of o's contact point relative to p's, in the tangent plane of the unit
// normal n (from p to o): v_rel = u_o - (v_p + r_p ω_p × n), v_t = v_rel - (v_rel·n) n,
// with u_o the velocity of o's contact point (a particle's v_o - r_o ω_o × n: the levers end
// at one point, so the pair's torques balance).
[[gnu::always_inline]] inline void tangentialSlip(const double u_o[3], const double v_p[3], const double w_p[3],
                                                  double r_p, const double n[3], double v_t[3]) {
  double wp_x_n[3], v_rel[3], along = 0;
  cross(w_p, n, wp_x_n);
  for (int c = 0; c < 3; ++c) {
    v_rel[c] = u_o[c] - (v_p[c] + r_p * wp_x_n[c]);
    along += v_rel[c] * n[c];
  }
  for (int c = 0; c < 3; ++c) v_t[c] = v_rel[c] - along * n[c];
}

// One contact's friction, written once for every loop (the scalar and batched pair loops,
// the walls, the contact output): o's contact-point velocity u_o = v_o - r_o ω_o × n, the
// slip, the tangential law's force f_o on o (-f_o on p; `state` advanced in place) and
// n × f_o, from which the loops take the torques -r_p n × f_o on p and -r_o n × f_o on o.
// A wall is o with its velocity at the contact point, ω_o = 0 and r_o = 0. Returns whether
// the contact slides.
template <class Friction>
[[gnu::always_inline]] inline bool contactFriction(const Friction &model, const ContactPair &pair, double overlap,
                                                   double f_n, const double n[3], const double v_p[3],
                                                   const double w_p[3], const double v_o[3], const double w_o[3],
                                                   double r_p, double r_o, double dt, double *state, double f_o[3],
                                                   double n_x_f[3]) {
  double wo_x_n[3], u_o[3], v_t[3];
  cross(w_o, n, wo_x_n);
  for (int c = 0; c < 3; ++c) u_o[c] = v_o[c] - r_o * wo_x_n[c];
  tangentialSlip(u_o, v_p, w_p, r_p, n, v_t);
  const bool sliding = model.force(pair, overlap, f_n, n, v_t, dt, state, f_o);
  cross(n, f_o, n_x_f);
  return sliding;
}
} // namespace detail

template <class Index>
[[gnu::always_inline]] inline ContactPair DemSolver::recordPair(const double *hot, Index a, Index b, PetscInt species,
                                                               const double *young, const double *shear) {
  ContactPair pair;
  const double r_a = hot[a + kHotR], r_b = hot[b + kHotR], m_a = hot[a + kHotM], m_b = hot[b + kHotM];
  pair.radius = r_a * r_b / (r_a + r_b);
  pair.mass = m_a * m_b / (m_a + m_b);
  const PetscInt s_ab = (PetscInt)hot[a + kHotSpecies] * species + (PetscInt)hot[b + kHotSpecies];
  pair.young = young[s_ab];
  pair.shear = shear[s_ab];
  return pair;
}

template <class Visit, class Miss> void DemSolver::forEachPairContact(Visit &&visit, Miss &&miss, double range) {
  const double *hot = hot_.data();
  const int *offsets = neighbors_.offsets.data(), *partners = neighbors_.partners.data();
  const int end_of_list = (int)neighbors_.partners.size();
  const bool accumulating = acc_.size() == kAcc * (size_t)set_.total();
  constexpr int kPrefetchAhead = 8;
  // Each row in chunks, in stages: the distance test of every candidate, then the normal
  // and overlap of the pairs found, then the visits. The test's outcome is then no branch
  // the processor often mispredicts, and the roots and divisions of the normals overlap
  // in a short loop instead of waiting in the visit's chain. 3.5 % of a step (issue 3);
  // staging the normal force as well was slower (it lost the roots the friction shares).
  constexpr int kChunk = 32;
  int touching[kChunk];
  double distance2[kChunk], overlaps[kChunk], normals[kChunk][3];
  for (PetscInt i = 0; i < set_.local; ++i) {
    const double *xi = &hot[kHot * i + kHotX];
    const double r_i = hot[kHot * i + kHotR];
    for (int chunk = offsets[i]; chunk < offsets[i + 1]; chunk += kChunk) {
      const int chunk_end = std::min(chunk + kChunk, offsets[i + 1]);
      int found = 0;
      for (int q = chunk; q < chunk_end; ++q) {
        const PetscInt j = partners[q];
        // The partners' records lie scattered over a few cell layers: ask for one a few
        // pairs ahead (the list has room: it ends with the last row's partners).
        if (q + kPrefetchAhead < end_of_list) {
          const size_t ahead = (size_t)partners[q + kPrefetchAhead];
          __builtin_prefetch(&hot[kHot * ahead]);
          __builtin_prefetch(&hot[kHot * ahead + 8]); // the record spans two cache lines
          if (accumulating) __builtin_prefetch(&acc_[kAcc * ahead], 1); // and its forces are added to
        }
        const double *xj = &hot[kHot * j + kHotX];
        const double r[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
        const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        const double reach = r_i + hot[kHot * j + kHotR] + range;
        touching[found] = q;
        distance2[found] = d2;
        found += !(d2 >= reach * reach); // no branch: a miss is overwritten by the next (NaN: a pair)
      }
      // The misses (their histories released), then the pairs found, in list order.
      for (int q = chunk, next = 0; q < chunk_end; ++q) {
        if (next < found && touching[next] == q) ++next;
        else miss(i, partners[q], q);
      }
      for (int t = 0; t < found; ++t) {
        const double *xj = &hot[kHot * partners[touching[t]] + kHotX];
        const double distance = std::sqrt(distance2[t]), inverse = 1.0 / distance;
        for (int c = 0; c < 3; ++c) normals[t][c] = (xj[c] - xi[c]) * inverse; // from i to j
        overlaps[t] = r_i + hot[kHot * partners[touching[t]] + kHotR] - distance; // < 0: a gap within range
      }
      for (int t = 0; t < found; ++t) visit(i, partners[touching[t]], touching[t], normals[t], overlaps[t]);
    }
  }
}

template <class Shape, class Visit, class Miss>
void DemSolver::forEachWallContact(const std::vector<Shape> &walls, const std::vector<WallCandidate> &candidates,
                                   Visit &&visit, Miss &&miss, double range) {
  for (size_t c = 0; c < candidates.size(); ++c) {
    const PetscInt p = candidates[c].particle;
    double overlap, n[3];
    if (walls[(size_t)candidates[c].wall].contact(&hot_[kHot * p + kHotX], hot_[kHot * p + kHotR] + range, &overlap,
                                                  n))
      visit(c, p, n, overlap - range);
    else miss(c);
  }
}

template <class Visit, class Miss, class Handover>
void DemSolver::forEachTriangleContact(const std::vector<WallCandidate> &candidates, Visit &&visit, Miss &&miss,
                                       Handover &&handover, double range) {
  const std::vector<TriangleWall> &triangles = meshes_.triangles();
  struct Found {
    double q[3], overlap, n[3];
    bool touching, kept;
  };
  std::vector<Found> found;
  for (size_t begin = 0, end; begin < candidates.size(); begin = end) {
    const PetscInt p = candidates[begin].particle;
    for (end = begin + 1; end < candidates.size() && candidates[end].particle == p;) ++end;
    const double *x = &hot_[kHot * p + kHotX], reach = hot_[kHot * p + kHotR] + range;
    found.resize(end - begin);
    for (size_t c = begin; c < end; ++c) {
      Found &f = found[c - begin];
      const TriangleWall &w = triangles[(size_t)candidates[c].wall];
      w.nearest(x, f.q);
      f.touching = w.contactFrom(x, f.q, reach, &f.overlap, f.n);
    }
    // A touching point that another touching triangle contains (a shared edge or vertex) is
    // that triangle's contact if its own point is elsewhere (nearer: the face beside an edge),
    // or, the same point, if it has the lower index. (By the points, not the distances: those
    // of a face and of its edge differ by less than round-off when the sphere is over the edge.)
    const double tolerance = 1e-9 * reach, tolerance2 = tolerance * tolerance;
    auto distance2 = [](const double u[3], const double v[3]) {
      return (u[0] - v[0]) * (u[0] - v[0]) + (u[1] - v[1]) * (u[1] - v[1]) + (u[2] - v[2]) * (u[2] - v[2]);
    };
    for (size_t c = begin; c < end; ++c) {
      Found &f = found[c - begin];
      f.kept = f.touching;
      for (size_t o = begin; o < end && f.kept; ++o) {
        const Found &g = found[o - begin];
        if (o == c || !g.touching) continue;
        const bool same_point = distance2(g.q, f.q) <= tolerance2;
        if (same_point && o > c) continue;
        double on[3];
        triangles[(size_t)candidates[o].wall].nearest(f.q, on);
        if (distance2(on, f.q) <= tolerance2) f.kept = false;
      }
    }
    for (size_t c = begin; c < end; ++c) {
      if (!found[c - begin].kept) continue;
      const int mesh = triangles[(size_t)candidates[c].wall].mesh;
      for (size_t o = begin; o < end; ++o)
        if (!found[o - begin].kept && triangles[(size_t)candidates[o].wall].mesh == mesh && handover(o, c)) break;
    }
    for (size_t c = begin; c < end; ++c) {
      const Found &f = found[c - begin];
      if (f.kept) visit(c, p, f.n, f.overlap - range);
      else miss(c);
    }
  }
}

// Inlined into the contact loops, as frictionForces is.
[[gnu::always_inline]] inline bool DemSolver::tangentialForce(const ContactPair &pair, PetscInt p, PetscInt o,
                                                            double *state, const double n[3], double overlap,
                                                            double rp, double ro, double f_n, double dt,
                                                            const double *wall_motion, double f_o[3],
                                                            double n_x_f[3]) const {
  const double *hot = hot_.data();
  const bool wall = o < 0;
  static constexpr double kAtRest[3] = {0, 0, 0};
  const double *v_o = wall ? (wall_motion ? wall_motion : kAtRest) : &hot[kHot * o + kHotV];
  const double *w_o = wall ? kAtRest : &hot[kHot * o + kHotW];
  const TangentialModel &law = wall ? *wall_tangential_ : *tangential_;
  return visitTangential(law, [&](const auto &model) __attribute__((always_inline)) {
    return detail::contactFriction(model, pair, overlap, f_n, n, &hot[kHot * p + kHotV], &hot[kHot * p + kHotW], v_o,
                                   w_o, rp, ro, dt, state, f_o, n_x_f);
  });
}

template <class NormalLaw, class Shape>
[[gnu::always_inline]] inline DemSolver::WallContact DemSolver::wallContact(const NormalLaw &law, const Shape &wall,
                                                                          PetscInt p, const double n[3],
                                                                          double overlap) const {
  const ParticleSet &a = set_;
  WallContact w;
  w.pair.young = moduli_.young_pw[(size_t)a.species[p]];
  w.pair.shear = moduli_.shear_pw[(size_t)a.species[p]];
  // A turning wall (a cylinder) moves at the contact point c = x - (r - δ/2) n. Its
  // curvature is not in the contact law: the contact is a plane's (R* = r).
  if constexpr (Shape::moves) {
    double point[3];
    for (int k = 0; k < 3; ++k) point[k] = hot_[kHot * p + kHotX + k] - (a.radius[p] - 0.5 * overlap) * n[k];
    wall.velocityAt(point, w.motion);
    wall.angularVelocity(w.motion + 3);
  }
  double approach = 0;
  for (int k = 0; k < 3; ++k) approach -= (hot_[kHot * p + kHotV + k] - w.motion[k]) * n[k];
  w.pair.radius = a.radius[p];
  w.pair.mass = a.mass[p];
  const double f = law.force(w.pair, overlap, approach);
  const double attraction = cohesion_ ? cohesion_->force(w.pair, overlap) : 0.0;
  w.f_net = f - attraction;
  w.f_friction = law.frictionLoad(w.pair, overlap, f) + friction_restore_ * attraction;
  return w;
}

} // namespace tsunagi::dem
