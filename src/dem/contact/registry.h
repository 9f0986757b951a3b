#pragma once
// Normal and tangential contact models chosen by name at run time, and their composition.
//
// A normal contact is one elastic law (normal.h) and one damping law (damping.h), chosen
// independently by name. Adding a model costs its struct, one registration line in
// registry.cpp and a test. A damping law is accepted only with a normal law of the exponent
// it is calibrated for (linear_dashpot: F_n ∝ δ; tsuji: F_n ∝ δ^{3/2}); anything else is
// refused with a message, since its restitution would not be the e asked for.
//
// A contact loop resolves the variants once, outside the loop (NormalContact::visit with
// the loop inside), rather than call NormalContact::force per pair; both use the one
// composition, ResolvedNormalLaw.
#include "dem/contact/contact_pair.h"
#include "dem/contact/damping.h"
#include "dem/contact/dmt.h"
#include "dem/contact/jkr.h"
#include "dem/contact/linear_tangential.h"
#include "dem/contact/mindlin_deresiewicz.h"
#include "dem/contact/mindlin_incremental.h"
#include "dem/contact/normal.h"
#include "dem/contact/tangential.h"

#include <algorithm>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace tsunagi::dem {

using NormalModel = std::variant<LinearNormal, HertzNormal, JkrNormal, DmtNormal>;
using DampingModel = std::variant<LinearDashpot, TsujiDamping>;

// The names users choose the models by, in registration order.
const std::vector<std::string> &normalModelNames();  // {"linear", "hertz", "jkr", "dmt"}
const std::vector<std::string> &dampingModelNames(); // {"linear_dashpot", "tsuji"}

// What selects and parameterises a normal contact.
struct NormalContactInput {
  std::string normal;             // one of normalModelNames()
  std::string damping;            // one of dampingModelNames()
  NormalParameters normal_params; // read by the normal model chosen (k_n for "linear")
  double restitution = 1.0;       // e in (0, 1]
};

// One elastic law and one damping law with their types known: the composition the
// contact loops use once the variants are resolved (std::visit outside the loop), and the
// one NormalContact::force uses.
//
// An adhesive elastic law (Normal::adhesive, normal.h) may pull (F_n < 0) and may hold a
// contact that has touched across a gap up to reach(pair); it gives its attraction (the
// part of F_n that pulls), the overlap of the Hertz contact of the same contact radius
// (which the damping, tangential and rolling laws, written for Hertz, then see) and the
// normal load the Coulomb limit sees. The composition asks only these, never the law's name.
template <class Normal, class Damping> struct ResolvedNormalLaw {
  const Normal &normal;
  const Damping &damping;
  static constexpr bool adhesive = Normal::adhesive;
  // Total normal force F_n + F_d (N, repulsive positive) at overlap δ (m; δ >= 0, or down to
  // -reach() for an adhesive law's contact) and overlap rate δ̇ (m/s). A damping law that
  // allows no attraction clips the repulsive part at zero; the adhesive law's pull stays.
  double force(const ContactPair &pair, double overlap, double overlap_rate) const {
    const double elastic = normal.force(pair, overlap);
    const double f_d = damping.force(pair, normal.kappa(pair), contactOverlap(pair, overlap), overlap_rate);
    if (Damping::allows_attraction) return elastic + f_d;
    const double pull = attraction(pair, overlap);
    return std::max(elastic + pull + f_d, 0.0) - pull;
  }
  // dF_n/dδ of the elastic law, N/m.
  double stiffness(const ContactPair &pair, double overlap) const { return normal.stiffness(pair, overlap); }
  // The attraction in F_n (N, >= 0).
  double attraction(const ContactPair &pair, double overlap) const {
    if constexpr (adhesive) return normal.attraction(pair, overlap);
    else return 0.0;
  }
  // The largest gap (m, >= 0) across which a contact that has touched still holds.
  double reach(const ContactPair &pair) const {
    if constexpr (adhesive) return normal.reach(pair);
    else return 0.0;
  }
  // Whether a contact at overlap δ acts: its surfaces overlap or, for an adhesive law, it has
  // touched (`touched`: its history's flag) and the gap is within reach().
  bool holds(const ContactPair &pair, double overlap, bool touched) const {
    if constexpr (adhesive) return overlap > 0 || (touched && overlap > -reach(pair));
    else return overlap > 0;
  }
  // The overlap of the Hertz contact with this contact's radius a: a²/R* (δ itself if the
  // law is not adhesive).
  double contactOverlap(const ContactPair &pair, double overlap) const {
    if constexpr (adhesive) return normal.contactOverlap(pair, overlap);
    else return overlap;
  }
  // The normal load the friction's Coulomb limit sees at elastic-plus-damping force f (N).
  double frictionLoad(const ContactPair &pair, double overlap, double f) const {
    if constexpr (adhesive) return normal.frictionLoad(pair, overlap, f);
    else return f;
  }
};

// One elastic law and one damping law, composed. Build it with createNormalContact(), which
// checks that the two fit.
struct NormalContact {
  NormalModel normal;
  DampingModel damping;
  // Calls f(law) with the ResolvedNormalLaw of the chosen models.
  template <class F> decltype(auto) visit(F &&f) const {
    return std::visit(
        [&](const auto &n, const auto &d) {
          return f(ResolvedNormalLaw<std::decay_t<decltype(n)>, std::decay_t<decltype(d)>>{n, d});
        },
        normal, damping);
  }
  // As ResolvedNormalLaw::force, through the variants (one pair at a time; loops use visit()).
  double force(const ContactPair &pair, double overlap, double overlap_rate) const {
    return visit([&](const auto &law) { return law.force(pair, overlap, overlap_rate); });
  }
  // dF_n/dδ of the elastic law, N/m.
  double stiffness(const ContactPair &pair, double overlap) const {
    return std::visit([&](const auto &n) { return n.stiffness(pair, overlap); }, normal);
  }
  // Duration of an undamped impact at closing speed v (m/s), s.
  double contactTime(const ContactPair &pair, double impact_speed) const {
    return std::visit([&](const auto &n) { return n.contactTime(pair, impact_speed); }, normal);
  }
  // Whether the elastic law is adhesive (ResolvedNormalLaw), and its reach (m).
  bool adhesive() const {
    return std::visit([](const auto &n) { return std::decay_t<decltype(n)>::adhesive; }, normal);
  }
  double reach(const ContactPair &pair) const {
    return visit([&](const auto &law) { return law.reach(pair); });
  }
};

// What the solver needs to know of the normal model `name` before it builds the contact:
// its exponent, options and properties (normal.h), the first damping law calibrated for
// its exponent (the default) and the first tangential law that fits it. None for an
// unknown name.
struct NormalModelTraits {
  double exponent;
  ModelOptions<NormalParameters> options;
  bool material_stiffness;
  bool adhesive; // holds touched contacts in tension (ResolvedNormalLaw)
  std::string default_tangential; // "none": frictionless unless asked
  std::string default_damping;
  std::string first_tangential;
};
std::optional<NormalModelTraits> normalModelTraits(const std::string &name);

// Builds the contact `input` names; no contact and a message if a name is unknown, a
// parameter is invalid, or the damping law does not fit the normal law.
std::optional<NormalContact> createNormalContact(const NormalContactInput &input,
                                                 std::string *message);

// Tangential laws (friction), chosen by name like the damping laws and, like them, each for
// the normal law of one exponent (`normal_exponent`): Mindlin's spring is the Hertz
// contact's, the linear spring a ratio of the linear law's k_n. A contact loop resolves the
// variant once (the batched pair kernel) or per contact (visitTangential). Each keeps
// stateSize() reals of history per contact; `fixed_state` is that size where it is known
// at compile time (the batched kernel takes those models), 0 where a parameter sets it.
using TangentialModel = std::variant<MindlinIncremental, MindlinCoulombDamped, MindlinDeresiewicz, LinearSpringCoulomb>;
// {"mindlin", "mindlin_total", "mindlin_deresiewicz", "linear"}
const std::vector<std::string> &tangentialModelNames();
// The options the tangential model `name` reads (none for an unknown name).
ModelOptions<TangentialParameters> tangentialModelOptions(const std::string &name);
// The largest stateSize() of any tangential model.
constexpr int kMaxTangentialState = 3 * MindlinDeresiewicz::max_slots + 2;
inline int tangentialStateSize(const TangentialModel &m) {
  return std::visit([](const auto &model) { return model.stateSize(); }, m);
}
// How much the stuck tangential spring cuts the DEM step (at least 1; stepSpeedup()).
inline double tangentialStepSpeedup(const TangentialModel &m) {
  return std::visit([](const auto &model) { return model.stepSpeedup(); }, m);
}
// The state size the batched kernel needs (fixed_state), 0 if the model is not batched.
inline int batchedTangentialState(const TangentialModel &m) {
  return std::visit([](const auto &model) { return std::decay_t<decltype(model)>::fixed_state; }, m);
}

// Calls f(model) with the model `m` holds, by an if-chain on its index: inlined into a contact
// loop, where std::visit's dispatch stayed an out-of-line call per contact.
template <size_t I = 0, class F>
[[gnu::always_inline]] inline decltype(auto) visitTangential(const TangentialModel &m, F &&f) {
  if constexpr (I + 1 < std::variant_size_v<TangentialModel>)
    if (m.index() != I) return visitTangential<I + 1>(m, std::forward<F>(f));
  return f(*std::get_if<I>(&m));
}

// The tangential law `name` for the normal contact `normal` (named `normal_name`, for the
// message), from `parameters` (its normal_stiffness is taken from the linear normal law);
// none and a message if the name is unknown, a parameter is invalid or the law does not fit
// the normal law.
std::optional<TangentialModel> createTangentialContact(const std::string &name, TangentialParameters parameters,
                                                       const NormalContact &normal, const std::string &normal_name,
                                                       std::string *message);

} // namespace tsunagi::dem
