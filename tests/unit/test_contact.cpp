// Contact models against closed forms and reference data.
//
// A small velocity-Verlet integrator of one head-on impact in the relative coordinate
// (reduced mass m*, overlap δ) measures contact duration, peak force and restitution:
//   - Hertz: Chung & Ooi (2011, Granular Matter 13:643) test 1 (two glass spheres, 20 m/s)
//     and test 2 (Al-alloy sphere on a rigid plane, 0.2 m/s) against Hertz theory and the
//     values of validation/reference/hertz_impacts_chung_ooi.csv;
//   - linear dashpot and Tsuji damping: realised e against the e asked for;
//   - Tsuji α(e) against validation/reference/tsuji_damping_alpha.csv;
//   - invalid input refused with a message naming the value;
//   - an elastic Hertz collision returns the kinetic energy;
//   - the errors time_step.h states for its time-step fraction;
//   - walls of a given material (particleElasticWall): moduli, the rigid limit, a Hertz
//     impact on a Mg-alloy plane and Chung & Ooi test 2 with the Mg-alloy sphere;
//   - tangential damping (MindlinCoulombDamped): bit identity with MindlinCoulomb at e = 1,
//     the logarithmic decrement of a stuck oscillation, the Coulomb cap;
//   - EPSD rolling resistance (ElasticPlasticRolling): -k_r θ, free rocking frequency and
//     decrement, the plastic limit under driven rotation, invalid parameters.
// The tests added with the last three carry the tag [contact] as well as [unit].
// Each measurement is also repeated with a deliberately wrong model (a factor 2 in a
// constant) to show the check would catch it.
#include "dem/coarse_grain.h"
#include "dem/contact/contact_pair.h"
#include "dem/contact/damping.h"
#include "dem/contact/normal.h"
#include "dem/contact/registry.h"
#include "dem/contact/rolling.h"
#include "dem/contact/tangential.h"
#include "dem/contact/time_step.h"
#include "reference_data.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace tsunagi::dem;
using Catch::Matchers::Contains;
using tsunagi::testing::ReferenceTable;
using tsunagi::testing::relativeError;

namespace {
constexpr double pi = 3.14159265358979323846;
}

namespace {
struct Impact {
  double duration = 0;      // s, from touch until the overlap is back to 0
  double peak_force = 0;    // N
  double max_overlap = 0;   // m
  double rebound_speed = 0; // m/s, separation rate when the overlap is back to 0
  long steps = 0;
};

// m* δ̈ = -F(δ, δ̇), δ(0) = 0, δ̇(0) = v > 0 (approach), integrated by velocity Verlet with
// step dt. The rate passed to F is the predicted end-of-step rate v_n + dt a_n (explicit,
// second order). The step that takes δ below 0 is cut where δ_n + v_n s + a_n s²/2 = 0;
// the duration and the rebound speed are taken there.
template <class Force> Impact impact(double mass, double speed, double dt, Force &&force) {
  Impact r;
  double x = 0, v = speed, t = 0;
  double a = -force(x, v) / mass;
  for (; r.steps < 1000000L; ++r.steps) {
    const double v_half = v + 0.5 * dt * a;
    const double x_new = x + dt * v_half;
    if (x_new < 0) {
      const double s = 2.0 * x / (-v + std::sqrt(std::max(0.0, v * v - 2.0 * a * x)));
      r.duration = t + s;
      r.rebound_speed = -(v + a * s);
      return r;
    }
    const double f_new = force(x_new, v + dt * a);
    const double a_new = -f_new / mass;
    v = v_half + 0.5 * dt * a_new;
    x = x_new;
    a = a_new;
    t += dt;
    r.peak_force = std::max(r.peak_force, f_new);
    r.max_overlap = std::max(r.max_overlap, x);
  }
  FAIL("impact did not end");
  return r;
}

ContactPair pairOf(const ContactBody &a, const ContactBody &b) {
  ContactPair pair;
  std::string message;
  REQUIRE(ContactPair::particleParticle(a, b, &pair, &message));
  return pair;
}
ContactPair wallPairOf(const ContactBody &a) {
  ContactPair pair;
  std::string message;
  REQUIRE(ContactPair::particleWall(a, &pair, &message));
  return pair;
}

// A sphere of Chung & Ooi's (2011) test `test`, from validation/reference/chung_ooi_2011_materials.csv.
ContactBody chungOoiSphere(int test, const std::string &material) {
  const ReferenceTable table("chung_ooi_2011_materials.csv");
  for (size_t r = 0; r < table.size(); ++r)
    if (table.number(r, "test") == test && table.text(r, "material") == material)
      return ContactBody::sphere(table.number(r, "radius_m"), table.number(r, "density_kg_m3"),
                                 table.number(r, "young_Pa"), table.number(r, "poisson"));
  FAIL(table.path() << " has no " << material << " in test " << test);
  return {};
}
// Test 1 (glass) and test 2 (Al alloy).
ContactBody glass() {
  return chungOoiSphere(1, "glass");
}
ContactBody aluminium() {
  return chungOoiSphere(2, "al_alloy");
}

// The elastic impact of row `name` of validation/reference/hertz_impacts_chung_ooi.csv:
// maximum overlap, peak force, duration and the pair's E*.
struct HertzReference {
  double max_overlap, peak_force, duration, young_star = 0;
};
HertzReference hertzReference(const std::string &name) {
  const ReferenceTable table("hertz_impacts_chung_ooi.csv");
  const size_t r = table.find("case", name);
  return {table.number(r, "max_overlap_m"), table.number(r, "peak_force_N"), table.number(r, "duration_s"),
          table.number(r, "young_star_Pa")};
}

NormalContact contactOf(const std::string &normal, const std::string &damping, double e,
                        double stiffness = 0) {
  std::string message;
  NormalContactInput input;
  input.normal = normal;
  input.damping = damping;
  input.normal_params.stiffness = stiffness;
  input.restitution = e;
  std::optional<NormalContact> contact = createNormalContact(input, &message);
  INFO(message);
  REQUIRE(contact);
  return *contact;
}

// Hertz theory of an elastic impact (written out here, independent of time_step.h).
struct HertzTheory {
  double max_overlap, peak_force, duration;
};
HertzTheory hertzTheory(const ContactPair &p, double v) {
  const double d = std::pow(15.0 * p.mass * v * v / (16.0 * p.young * std::sqrt(p.radius)), 0.4);
  const double f = 4.0 / 3.0 * p.young * std::sqrt(p.radius) * std::pow(d, 1.5);
  const double t = 2.868 * std::pow(p.mass * p.mass / (p.radius * p.young * p.young * v), 0.2);
  return {d, f, t};
}

// Restitution of one impact of `contact` at speed v, with dt = t_c(elastic Hertz) / steps.
double measuredRestitution(const NormalContact &contact, const ContactPair &pair, double v,
                           double steps_per_contact) {
  const double dt = hertzContactTime(pair, v) / steps_per_contact;
  const Impact r =
      impact(pair.mass, v, dt, [&](double x, double rate) { return contact.force(pair, x, rate); });
  return r.rebound_speed / v;
}

} // namespace

TEST_CASE("Effective pair properties", "[unit]") {
  const ContactBody g = glass();
  CHECK(g.mass == Approx(4.0 / 3.0 * pi * 1e-6 * 2800));
  const ContactPair pp = pairOf(g, g);
  CHECK(pp.radius == Approx(0.005));
  CHECK(pp.mass == Approx(0.5 * g.mass));
  CHECK(pp.young == Approx(hertzReference("test1_glass").young_star));
  CHECK(pp.shear == Approx(4.8e10 / (4.0 * 1.8 * 1.2)));

  const ContactPair pw = wallPairOf(aluminium());
  CHECK(pw.radius == Approx(0.10));
  CHECK(pw.mass == Approx(aluminium().mass));
  CHECK(pw.young == Approx(7.0e10 / 0.91));
  CHECK(pw.shear == Approx(7.0e10 / (2.0 * 1.7 * 1.3)));

  // Unequal bodies: the harmonic means.
  const ContactBody a{0.002, 1e-3, 1e9, 0.3}, b{0.006, 3e-3, 2e9, 0.25};
  const ContactPair ab = pairOf(a, b);
  CHECK(ab.radius == Approx(0.0015));
  CHECK(ab.mass == Approx(0.75e-3));
  CHECK(1.0 / ab.young == Approx(0.91 / 1e9 + (1 - 0.0625) / 2e9));
  CHECK(1.0 / ab.shear == Approx(2 * 1.7 * 1.3 / 1e9 + 2 * 1.75 * 1.25 / 2e9));
}

TEST_CASE("Effective pair properties: a shear modulus of its own", "[unit]") {
  // G given (-dem_shear_modulus): Mindlin's term (2 - ν)/G replaces 2(2 - ν)(1 + ν)/E; E* stays.
  const ContactBody a{0.002, 1e-3, 1e9, 0.3}, b{0.006, 3e-3, 2e9, 0.25};
  ContactBody a_shear = a, b_shear = b;
  a_shear.shear = 1e9 / (2 * 1.3); // the isotropic value: the same pair
  b_shear.shear = 0.3e9;           // not isotropic (E/(2(1+ν)) = 0.8e9)
  const ContactPair isotropic = pairOf(a, b), given = pairOf(a_shear, b_shear), same = pairOf(a_shear, b);
  CHECK(same.shear == Approx(isotropic.shear).epsilon(1e-14));
  CHECK(given.young == isotropic.young);
  CHECK(1.0 / given.shear == Approx(1.7 / a_shear.shear + 1.75 / 0.3e9).epsilon(1e-14));
  const ContactPair wall = wallPairOf(b_shear);
  CHECK(1.0 / wall.shear == Approx(1.75 / 0.3e9).epsilon(1e-14));

  ContactPair pair;
  std::string message;
  ContactBody negative = b;
  negative.shear = -1e9;
  CHECK_FALSE(ContactPair::particleParticle(a, negative, &pair, &message));
  CHECK_THAT(message, Contains("shear modulus G"));
}

TEST_CASE("Normal laws: closed forms", "[unit]") {
  const ContactPair pair = pairOf(glass(), glass());
  std::string message;
  const auto linear = LinearNormal::create({2.0e5}, &message);
  REQUIRE(linear);
  CHECK(linear->force(pair, 1e-4) == Approx(20.0));
  CHECK(linear->stiffness(pair, 1e-4) == Approx(2.0e5));
  CHECK(linear->kappa(pair) == Approx(2.0e5));
  CHECK(linear->force(pair, -1e-4) == 0.0);

  const auto hertz = HertzNormal::create({}, &message);
  REQUIRE(hertz);
  const double kappa = 4.0 / 3.0 * 2.5e10 * std::sqrt(0.005);
  CHECK(hertz->kappa(pair) == Approx(kappa));
  CHECK(hertz->force(pair, 1e-4) == Approx(kappa * 1e-6));
  CHECK(hertz->stiffness(pair, 1e-4) == Approx(1.5 * kappa * 1e-2));
  // dF/dδ by central difference.
  const double h = 1e-9;
  CHECK(hertz->stiffness(pair, 1e-4) ==
        Approx((hertz->force(pair, 1e-4 + h) - hertz->force(pair, 1e-4 - h)) / (2 * h))
            .epsilon(1e-6));
  CHECK(hertz->force(pair, -1e-4) == 0.0);
}

TEST_CASE("Normal laws: the elastic energy is the work of the force", "[unit]") {
  const ContactPair pair = pairOf(glass(), glass());
  std::string message;
  const auto linear = LinearNormal::create({2.0e5}, &message);
  const auto hertz = HertzNormal::create({}, &message);
  REQUIRE(linear);
  REQUIRE(hertz);
  // Simpson's rule on 2000 intervals of [0, δ]: exact for the linear law, ~1e-9 relative
  // for δ^{3/2} (the error comes from the sqrt singularity of the derivative at 0).
  auto work = [&](const auto &law, double overlap) {
    const int n = 2000;
    const double h = overlap / n;
    double sum = law.force(pair, 0.0) + law.force(pair, overlap);
    for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * law.force(pair, k * h);
    return sum * h / 3.0;
  };
  for (double overlap : {1e-6, 1e-4, 3e-3}) {
    CHECK(linear->energy(pair, overlap) == Approx(work(*linear, overlap)).epsilon(1e-12));
    CHECK(hertz->energy(pair, overlap) == Approx(work(*hertz, overlap)).epsilon(1e-7));
  }
  CHECK(linear->energy(pair, -1e-4) == 0.0);
  CHECK(hertz->energy(pair, -1e-4) == 0.0);
}

TEST_CASE("Hertz impact: Chung & Ooi 2011 tests 1 and 2", "[unit]") {
  const NormalContact elastic = contactOf("hertz", "tsuji", 1.0);
  struct Case {
    const char *name;
    ContactPair pair;
    double speed;
    HertzReference reference;
  };
  const Case cases[] = {
      {"test 1: glass spheres, 20 m/s", pairOf(glass(), glass()), 20.0, hertzReference("test1_glass")},
      {"test 2: Al-alloy sphere on a rigid plane, 0.2 m/s", wallPairOf(aluminium()), 0.2,
       hertzReference("test2_al_alloy_rigid_plane")},
  };
  for (const Case &c : cases) {
    INFO(c.name);
    const HertzTheory theory = hertzTheory(c.pair, c.speed);
    CHECK(relativeError(hertzContactTime(c.pair, c.speed), theory.duration) < 1e-3);
    // The table has six digits; the duration here rounds the coefficient 2.8683 to 2.868.
    CHECK(relativeError(theory.max_overlap, c.reference.max_overlap) < 1e-5);
    CHECK(relativeError(theory.peak_force, c.reference.peak_force) < 1e-5);
    CHECK(relativeError(theory.duration, c.reference.duration) < 2e-4);

    const double dt = theory.duration / 2000;
    auto force = [&](double x, double rate) { return elastic.force(c.pair, x, rate); };
    const Impact r = impact(c.pair.mass, c.speed, dt, force);
    INFO("duration " << r.duration << " s (theory " << theory.duration << "), peak force "
                     << r.peak_force << " N (theory " << theory.peak_force << "), overlap "
                     << r.max_overlap << " m (theory " << theory.max_overlap << ")");
    CHECK(relativeError(r.duration, theory.duration) < 0.01);
    CHECK(relativeError(r.peak_force, theory.peak_force) < 0.01);
    CHECK(relativeError(r.max_overlap, theory.max_overlap) < 0.01);

    // A factor 2 in κ would be caught: t_c ∝ κ^{-2/5}, F_max ∝ κ^{2/5}.
    const Impact wrong = impact(c.pair.mass, c.speed, dt,
                                [&](double x, double rate) { return 2.0 * force(x, rate); });
    CHECK(relativeError(wrong.duration, theory.duration) > 0.1);
    CHECK(relativeError(wrong.peak_force, theory.peak_force) > 0.1);
  }
}

TEST_CASE("Elastic Hertz collision returns the kinetic energy", "[unit]") {
  const NormalContact elastic = contactOf("hertz", "tsuji", 1.0);
  REQUIRE(std::get<TsujiDamping>(elastic.damping).alpha() == 0.0);
  for (const auto &[pair_, v_] :
       {std::pair{pairOf(glass(), glass()), 20.0}, std::pair{wallPairOf(aluminium()), 0.2}}) {
    const ContactPair pair = pair_; // named copies: lambdas cannot capture bindings in C++17
    const double v = v_;
    const double dt = hertzContactTime(pair, v) / 2000;
    const Impact r = impact(pair.mass, v, dt,
                            [&](double x, double rate) { return elastic.force(pair, x, rate); });
    const double energy_ratio = (r.rebound_speed * r.rebound_speed) / (v * v);
    INFO("v = " << v << " m/s: E_out/E_in - 1 = " << energy_ratio - 1);
    CHECK(std::abs(energy_ratio - 1) < 1e-6);
    // A restitution of 0.9995 (0.1 % energy loss) would be caught.
    const NormalContact lossy = contactOf("hertz", "tsuji", 0.9995);
    const double e = measuredRestitution(lossy, pair, v, 2000);
    CHECK(std::abs(e * e - 1) > 1e-4);
  }
}

TEST_CASE("Linear spring-dashpot: realised restitution and contact time", "[unit]") {
  const ContactPair pair = pairOf(glass(), glass());
  const double k = 1.0e6, v = 1.0;
  // ζ(e) from validation/reference/linear_dashpot_restitution.csv (e = 1 has no dashpot).
  const ReferenceTable table("linear_dashpot_restitution.csv");
  REQUIRE(table.size() == 14);
  for (size_t row = 0; row + 1 < table.size(); ++row) {
    const double e = table.number(row, "e"), zeta = table.number(row, "zeta");
    INFO("e = " << e);
    const NormalContact contact = contactOf("linear", "linear_dashpot", e, k);
    const LinearDashpot &dashpot = std::get<LinearDashpot>(contact.damping);
    CHECK(dashpot.dampingRatio() == Approx(zeta).margin(1e-6));
    CHECK(dashpot.restitution() == e);
    const double eta = dashpot.coefficient(pair, k);
    const double t_c = linearContactTime(pair, k, eta);
    CHECK(t_c * std::sqrt(k / pair.mass) == Approx(pi / std::sqrt(1 - zeta * zeta)).epsilon(1e-5));
    CHECK(t_c * std::sqrt(k / pair.mass) == Approx(table.number(row, "tc_times_omega0")).epsilon(1e-6));

    auto force = [&](double x, double rate) { return contact.force(pair, x, rate); };
    const Impact r = impact(pair.mass, v, t_c / 2000, force);
    INFO("measured e = " << r.rebound_speed / v << ", duration " << r.duration << " s (theory "
                         << t_c << ")");
    CHECK(relativeError(r.rebound_speed / v, e) < 0.005);
    CHECK(relativeError(1 - r.rebound_speed / v, 1 - e) < 0.005); // the loss, near e = 1
    CHECK(relativeError(r.duration, t_c) < 1e-3);

    // A factor 2 in η would be caught (halved: doubled, e = 0.1 would be overdamped): in e at
    // low restitution, in the loss 1 - e near 1.
    const LinearNormal &spring = std::get<LinearNormal>(contact.normal);
    const Impact wrong = impact(pair.mass, v, t_c / 2000, [&](double x, double rate) {
      return spring.force(pair, x) + 0.5 * dashpot.force(pair, k, x, rate);
    });
    const double e_wrong = wrong.rebound_speed / v;
    CHECK(std::max(relativeError(e_wrong, e), relativeError(1 - e_wrong, 1 - e)) > 0.2);
  }
}

TEST_CASE("Tsuji damping: alpha(e) against the computed table", "[unit]") {
  const ReferenceTable table("tsuji_damping_alpha.csv");
  CHECK(table.size() == 14);
  for (size_t row = 0; row < table.size(); ++row) {
    const double e = table.number(row, "e"), alpha_table = table.number(row, "alpha");
    std::string message;
    const auto damping = TsujiDamping::create(e, &message);
    REQUIRE(damping);
    INFO("e = " << e << ": alpha = " << damping->alpha() << ", table " << alpha_table);
    // The table gives α to 5 decimals, accurate to about 1e-5.
    CHECK(std::abs(damping->alpha() - alpha_table) < 1e-4);
    CHECK(relativeError(damping->alpha(), alpha_table) < 1e-3);
    // The forward map at the table's α.
    CHECK(TsujiDamping::restitutionFor(alpha_table) == Approx(e).margin(1e-4));
    // A 1 % error in α would be caught where α is not tiny.
    if (alpha_table > 0.05)
      CHECK(std::abs(1.01 * alpha_table - damping->alpha()) > 1e-4);
  }
}

TEST_CASE("Tsuji damping: realised restitution independent of impact speed", "[unit]") {
  const ContactPair pair = pairOf(glass(), glass());
  for (double e : {0.1, 0.5, 0.9}) {
    const NormalContact contact = contactOf("hertz", "tsuji", e);
    const TsujiDamping &tsuji = std::get<TsujiDamping>(contact.damping);
    for (double v : {0.1, 1.0, 10.0}) {
      const double measured = measuredRestitution(contact, pair, v, 2000);
      INFO("e = " << e << ", v = " << v << " m/s: measured e = " << measured);
      CHECK(relativeError(measured, e) < 0.01);
    }
    // α off by a factor 2 would be caught.
    const double v = 1.0, dt = hertzContactTime(pair, v) / 2000;
    const HertzNormal hertz;
    const Impact r = impact(pair.mass, v, dt, [&](double x, double rate) {
      const double f = hertz.force(pair, x) + 2.0 * tsuji.force(pair, hertz.kappa(pair), x, rate);
      return std::max(f, 0.0);
    });
    CHECK(relativeError(r.rebound_speed / v, e) > 0.05);
  }
}

TEST_CASE("Composed contact: clipping and stiffness", "[unit]") {
  const ContactPair pair = pairOf(glass(), glass());
  const NormalContact tsuji = contactOf("hertz", "tsuji", 0.3);
  const NormalContact dashpot = contactOf("linear", "linear_dashpot", 0.3, 1e6);
  // Separating fast at a small overlap: the dashpot pulls, Tsuji's law is clipped at 0.
  CHECK(dashpot.force(pair, 1e-7, -1.0) < 0.0);
  CHECK(tsuji.force(pair, 1e-7, -1.0) == 0.0);
  CHECK(tsuji.force(pair, 1e-5, 0.5) > HertzNormal().force(pair, 1e-5));
  CHECK(dashpot.stiffness(pair, 1e-5) == Approx(1e6));
  CHECK(tsuji.stiffness(pair, 1e-4) == Approx(HertzNormal().stiffness(pair, 1e-4)));
  CHECK(tsuji.force(pair, -1e-6, 1.0) == 0.0);
}

TEST_CASE("Registry: names and refused combinations", "[unit]") {
  CHECK(normalModelNames() == std::vector<std::string>{"linear", "hertz", "jkr", "dmt"});
  CHECK(dampingModelNames() == std::vector<std::string>{"linear_dashpot", "tsuji"});

  std::string message;
  NormalContactInput input;
  input.restitution = 0.5;
  input.normal_params.stiffness = 1e5;

  input.normal = "linear";
  input.damping = "tsuji";
  CHECK_FALSE(createNormalContact(input, &message));
  CHECK_THAT(message, Contains("'tsuji'") && Contains("hertz") && Contains("linear_dashpot"));

  input.normal = "hertz";
  input.damping = "linear_dashpot";
  CHECK_FALSE(createNormalContact(input, &message));
  CHECK_THAT(message, Contains("'linear_dashpot'") && Contains("use damping: tsuji"));

  input.normal = "hooke";
  CHECK_FALSE(createNormalContact(input, &message));
  CHECK_THAT(message, Contains("'hooke'") && Contains("linear, hertz"));

  input.normal = "hertz";
  input.damping = "viscoelastic";
  CHECK_FALSE(createNormalContact(input, &message));
  CHECK_THAT(message, Contains("'viscoelastic'") && Contains("linear_dashpot, tsuji"));

  input.damping = "tsuji";
  CHECK(createNormalContact(input, &message));
  input.normal = "linear";
  input.damping = "linear_dashpot";
  CHECK(createNormalContact(input, &message));
}

TEST_CASE("Invalid contact parameters are refused with the value", "[unit]") {
  std::string message;
  for (double e : {0.0, -0.2, 1.25, std::nan("")}) {
    INFO("e = " << e);
    message.clear();
    CHECK_FALSE(LinearDashpot::create(e, &message));
    CHECK_THAT(message, Contains(detail::showValue(e)) && Contains("(0, 1]"));
    message.clear();
    CHECK_FALSE(TsujiDamping::create(e, &message));
    CHECK_THAT(message, Contains(detail::showValue(e)) && Contains("(0, 1]"));
  }
  CHECK(TsujiDamping::create(1.0, &message));
  CHECK(LinearDashpot::create(1.0, &message));
  CHECK_FALSE(TsujiDamping::create(1e-12, &message)); // beyond what α <= 1e4 reaches
  CHECK_THAT(message, Contains("1e-12"));

  for (double k : {-2.5e4, 0.0, std::numeric_limits<double>::infinity()}) {
    message.clear();
    CHECK_FALSE(LinearNormal::create({k}, &message));
    CHECK_THAT(message, Contains(detail::showValue(k)) && Contains("k_n"));
  }

  // Poisson's ratio outside (-1, 0.5), in either body or against a wall.
  ContactPair pair;
  for (double nu : {0.7, 0.5, -1.0, -1.5}) {
    INFO("nu = " << nu);
    const ContactBody bad{0.01, 1e-3, 1e9, nu};
    message.clear();
    CHECK_FALSE(ContactPair::particleParticle(glass(), bad, &pair, &message));
    CHECK_THAT(message,
               Contains("particle 2") && Contains("Poisson") && Contains(detail::showValue(nu)));
    message.clear();
    CHECK_FALSE(ContactPair::particleWall(bad, &pair, &message));
    CHECK_THAT(message, Contains(detail::showValue(nu)));
  }
  CHECK_FALSE(ContactPair::particleParticle({-0.01, 1e-3, 1e9, 0.3}, glass(), &pair, &message));
  CHECK_THAT(message, Contains("particle 1") && Contains("radius") && Contains("-0.01"));
  CHECK_FALSE(ContactPair::particleWall({0.01, 1e-3, -3e9, 0.3}, &pair, &message));
  CHECK_THAT(message, Contains("Young") && Contains("-3e+09"));

  // Through the registry, the model's message comes back.
  NormalContactInput input{"linear", "linear_dashpot", {-7.0}, 0.5};
  CHECK_FALSE(createNormalContact(input, &message));
  CHECK_THAT(message, Contains("-7"));
  input = {"hertz", "tsuji", {}, 1.5};
  CHECK_FALSE(createNormalContact(input, &message));
  CHECK_THAT(message, Contains("1.5"));
}

TEST_CASE("Time step: errors at 1/20 of the contact time", "[unit]") {
  // The accuracy time_step.h states for dt = contact_time_fraction * t_c.
  CHECK(stableTimeStep(1.0) == Approx(1.0 / 20.0));
  CHECK(stableTimeStep(1.0, 0.01) == Approx(0.01));
  const ContactPair pair = pairOf(glass(), glass());
  const double v = 20.0;
  const HertzTheory theory = hertzTheory(pair, v);
  const NormalContact elastic = contactOf("hertz", "tsuji", 1.0);
  const Impact r = impact(pair.mass, v, stableTimeStep(hertzContactTime(pair, v)),
                          [&](double x, double rate) { return elastic.force(pair, x, rate); });
  INFO("dt = t_c/20: duration error "
       << relativeError(r.duration, theory.duration) << ", peak force error "
       << relativeError(r.peak_force, theory.peak_force) << ", rebound speed error "
       << relativeError(r.rebound_speed, v));
  CHECK(relativeError(r.duration, theory.duration) < 0.005);
  CHECK(relativeError(r.peak_force, theory.peak_force) < 0.005);
  CHECK(relativeError(r.rebound_speed, v) < 0.01);
  // Realised restitution: {e, bound for tsuji, bound for linear_dashpot} at t_c/20.
  const double rows[][3] = {{0.9, 0.005, 0.015}, {0.5, 0.015, 0.01}, {0.1, 0.07, 0.035}};
  for (const auto &row : rows) {
    const double e = row[0];
    const NormalContact tsuji = contactOf("hertz", "tsuji", e);
    const double measured = measuredRestitution(tsuji, pair, v, 20);
    const double k = 1e6;
    const NormalContact linear = contactOf("linear", "linear_dashpot", e, k);
    const double eta = std::get<LinearDashpot>(linear.damping).coefficient(pair, k);
    const double t_c = linearContactTime(pair, k, eta);
    const Impact rl = impact(pair.mass, v, stableTimeStep(t_c),
                             [&](double x, double rate) { return linear.force(pair, x, rate); });
    INFO("e = " << e << " at dt = t_c/20: tsuji " << measured << ", linear_dashpot "
                << rl.rebound_speed / v);
    CHECK(relativeError(measured, e) < row[1]);
    CHECK(relativeError(rl.rebound_speed / v, e) < row[2]);
  }
  // Tsuji's e converges only about linearly in dt (δ^{1/4} is not smooth at first touch):
  // a strongly damped contact needs t_c/200 for 1 %.
  const double e_fine = measuredRestitution(contactOf("hertz", "tsuji", 0.1), pair, v, 200);
  CHECK(relativeError(e_fine, 0.1) < 0.01);
  // Linear contact time: closed form, and +inf when overdamped.
  CHECK(linearContactTime(pair, 1e6, 0.0) == Approx(pi * std::sqrt(pair.mass / 1e6)));
  CHECK(std::isinf(linearContactTime(pair, 1e6, 2.0 * std::sqrt(pair.mass * 1e6))));
}

// ---------------------------------------------------------------------------------------
// Walls of a given material (ContactPair::particleElasticWall).
// ---------------------------------------------------------------------------------------

TEST_CASE("Elastic wall: effective moduli and the rigid limit", "[unit][contact]") {
  const ContactBody al = aluminium();
  ContactPair pair, rigid;
  std::string message;
  // Al alloy (7.0e10, 0.30) on a Mg-alloy plane (4.0e10, 0.35), moduli written out by hand.
  REQUIRE(ContactPair::particleElasticWall(al, 4.0e10, 0.35, &pair, &message));
  CHECK(pair.radius == al.radius);
  CHECK(pair.mass == al.mass);
  CHECK(1.0 / pair.young == Approx(0.91 / 7.0e10 + (1 - 0.1225) / 4.0e10).epsilon(1e-14));
  CHECK(pair.young == Approx(2.8622540e10).epsilon(1e-7));
  CHECK(1.0 / pair.shear ==
        Approx(2 * 1.7 * 1.3 / 7.0e10 + 2 * 1.65 * 1.35 / 4.0e10).epsilon(1e-14));

  // E_w = inf is the rigid wall bit for bit; a very stiff wall approaches it.
  REQUIRE(ContactPair::particleWall(al, &rigid, &message));
  REQUIRE(ContactPair::particleElasticWall(al, std::numeric_limits<double>::infinity(), 0.35,
                                           &pair, &message));
  CHECK(pair.young == rigid.young);
  CHECK(pair.shear == rigid.shear);
  REQUIRE(ContactPair::particleElasticWall(al, 7.0e16, 0.35, &pair, &message));
  CHECK(relativeError(pair.young, rigid.young) < 2e-6); // ~ E_p/E_w
  CHECK(relativeError(pair.young, rigid.young) > 1e-7); // ... but not ignored
  CHECK(relativeError(pair.shear, rigid.shear) < 2e-6);

  // A wall of the particle's own material: the same E* and G* as two such particles.
  ContactBody big = al;
  big.radius = 1e6;
  big.mass = 1e12;
  const ContactPair twin = pairOf(al, big);
  REQUIRE(ContactPair::particleElasticWall(al, al.young, al.poisson, &pair, &message));
  CHECK(pair.young == Approx(twin.young).epsilon(1e-14));
  CHECK(pair.shear == Approx(twin.shear).epsilon(1e-14));
  CHECK(pair.young == Approx(0.5 * rigid.young).epsilon(1e-14));

  // Invalid wall materials are refused with the value.
  for (double e_w : {0.0, -4.0e10, std::nan("")}) {
    message.clear();
    CHECK_FALSE(ContactPair::particleElasticWall(al, e_w, 0.35, &pair, &message));
    CHECK_THAT(message, Contains("wall") && Contains("Young") && Contains(detail::showValue(e_w)));
  }
  for (double nu : {0.5, 0.7, -1.0, std::nan("")}) {
    message.clear();
    CHECK_FALSE(ContactPair::particleElasticWall(al, 4.0e10, nu, &pair, &message));
    CHECK_THAT(message, Contains("wall") && Contains("Poisson") && Contains(detail::showValue(nu)));
  }
  message.clear();
  CHECK_FALSE(ContactPair::particleElasticWall({0.1, -1.0, 7e10, 0.3}, 4.0e10, 0.35, &pair,
                                               &message));
  CHECK_THAT(message, Contains("particle") && Contains("mass"));
}

TEST_CASE("Elastic wall: Hertz impact on a Mg-alloy plane and Chung & Ooi test 2",
          "[unit][contact]") {
  const NormalContact elastic = contactOf("hertz", "tsuji", 1.0);
  std::string message;
  struct Case {
    const char *name;
    ContactBody sphere;
    double wall_young, wall_poisson;
    HertzReference reference;
  };
  const ContactBody magnesium = chungOoiSphere(2, "mg_alloy");
  const double inf = std::numeric_limits<double>::infinity();
  const Case cases[] = {
      // Chung & Ooi (2011) test 2 puts each alloy sphere on a RIGID plane.
      {"Chung & Ooi test 2: Mg-alloy sphere on a rigid plane (E_w = inf)", magnesium, inf, 0.35,
       hertzReference("test2_mg_alloy_rigid_plane")},
      // Al-alloy sphere on an elastic Mg-alloy plane: E* = 2.8623e10 Pa (not a case of the
      // benchmark; Hertz theory with this E*, computed by hand: 73.83 um, 7.656 kN, 1086.5 us).
      {"Al-alloy sphere on a Mg-alloy plane", aluminium(), 4.0e10, 0.35, {73.832e-6, 7.6562e3, 1086.54e-6}},
  };
  for (const Case &c : cases) {
    INFO(c.name);
    ContactPair pair;
    REQUIRE(ContactPair::particleElasticWall(c.sphere, c.wall_young, c.wall_poisson, &pair,
                                             &message));
    const double v = 0.2;
    const HertzTheory theory = hertzTheory(pair, v);
    CHECK(relativeError(theory.max_overlap, c.reference.max_overlap) < 1e-4);
    CHECK(relativeError(theory.peak_force, c.reference.peak_force) < 1e-4);
    CHECK(relativeError(theory.duration, c.reference.duration) < 2e-4); // 2.868 vs 2.8683

    const double dt = theory.duration / 2000;
    const Impact r = impact(pair.mass, v, dt,
                            [&](double x, double rate) { return elastic.force(pair, x, rate); });
    INFO("duration " << r.duration << " s (theory " << theory.duration << ", error "
                     << relativeError(r.duration, theory.duration) << "), peak force "
                     << r.peak_force << " N (theory " << theory.peak_force << ", error "
                     << relativeError(r.peak_force, theory.peak_force) << ")");
    // At t_c/2000 velocity Verlet gives 9e-5 (duration) and 2e-7 (peak force).
    CHECK(relativeError(r.duration, theory.duration) < 1e-3);
    CHECK(relativeError(r.peak_force, theory.peak_force) < 1e-3);

    // Treating the elastic plane as rigid would be caught (E* 2.7 times too large).
    if (std::isfinite(c.wall_young)) {
      const ContactPair rigid = wallPairOf(c.sphere);
      const Impact wrong = impact(rigid.mass, v, dt, [&](double x, double rate) {
        return elastic.force(rigid, x, rate);
      });
      CHECK(relativeError(wrong.duration, theory.duration) > 0.1);
      CHECK(relativeError(wrong.peak_force, theory.peak_force) > 0.1);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Tangential damping (MindlinCoulombDamped, tangential.h).
// ---------------------------------------------------------------------------------------
namespace {
double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm3(const double a[3]) {
  return std::sqrt(dot3(a, a));
}
// A random unit vector.
void randomUnit(std::mt19937 &rng, double n[3]) {
  std::normal_distribution<double> normal(0.0, 1.0);
  do {
    for (int c = 0; c < 3; ++c) n[c] = normal(rng);
  } while (norm3(n) < 1e-3);
  const double length = norm3(n);
  for (int c = 0; c < 3; ++c) n[c] /= length;
}
// Logarithmic decrement of a damped linear oscillator of damping ratio ζ.
double logDecrement(double zeta) {
  return 2.0 * pi * zeta / std::sqrt(1.0 - zeta * zeta);
}
} // namespace

TEST_CASE("Tangential damping off: bit-identical to MindlinCoulomb", "[unit][contact]") {
  std::string message;
  const double mu = 0.3;
  const auto plain = MindlinCoulomb::create(mu, &message);
  const auto undamped = MindlinCoulombDamped::create(mu, 1.0, &message);
  const auto damped = MindlinCoulombDamped::create(mu, 0.9, &message);
  REQUIRE(plain);
  REQUIRE(undamped);
  REQUIRE(damped);
  CHECK(undamped->beta() == 0.0);
  const ContactPair pair = pairOf(glass(), glass());
  const HertzNormal hertz;
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int slid = 0, stuck = 0, differs = 0;
  for (int sequence = 0; sequence < 20; ++sequence) {
    // A contact carried over 50 steps, its normal turning, so the projection, the spring
    // growth and the Coulomb reset are all exercised with one history.
    double xi_a[3], xi_b[3], xi_c[3];
    for (int c = 0; c < 3; ++c) xi_a[c] = xi_b[c] = xi_c[c] = 1e-6 * (unit(rng) - 0.5);
    for (int step = 0; step < 50; ++step) {
      const double overlap = 1e-7 + 1e-4 * unit(rng);
      const double f_n = hertz.force(pair, overlap) * (0.2 + 1.6 * unit(rng));
      const double dt = 1e-6 * (0.5 + unit(rng));
      double normal[3], v_t[3];
      randomUnit(rng, normal);
      const double speed = std::pow(10.0, -2.0 + 3.5 * unit(rng)); // 0.01 to 30 m/s
      for (int c = 0; c < 3; ++c) v_t[c] = speed * (unit(rng) - 0.5);
      const double along = dot3(v_t, normal);
      for (int c = 0; c < 3; ++c) v_t[c] -= along * normal[c];
      double f_a[3], f_b[3], f_c[3];
      plain->force(pair, overlap, f_n, normal, v_t, dt, xi_a, f_a);
      undamped->force(pair, overlap, f_n, normal, v_t, dt, xi_b, f_b);
      damped->force(pair, overlap, f_n, normal, v_t, dt, xi_c, f_c);
      for (int c = 0; c < 3; ++c) {
        CHECK(f_b[c] == f_a[c]); // exact, not Approx
        CHECK(xi_b[c] == xi_a[c]);
      }
      if (norm3(f_a) >= mu * f_n * (1 - 1e-12))
        ++slid;
      else
        ++stuck;
      if (f_c[0] != f_a[0] || f_c[1] != f_a[1] || f_c[2] != f_a[2])
        ++differs;
    }
  }
  INFO(slid << " sliding, " << stuck << " sticking steps");
  CHECK(slid > 50); // both branches covered
  CHECK(stuck > 50);
  CHECK(differs > 500); // the comparison can tell damping from none
}

TEST_CASE("Tangential damping: logarithmic decrement of a stuck oscillation", "[unit][contact]") {
  // A glass sphere pressed on a rigid wall at fixed overlap δ, displaced tangentially and
  // released without rotation: m ẍ = -k_t x - γ_t ẋ (the contact sticks), a linear
  // oscillator with ω = sqrt(k_t/m), ζ_t = sqrt(5/6) |β|; successive maxima of x fall by
  // exp(-Λ), Λ = 2π ζ_t / sqrt(1 - ζ_t²), and are T_d = 2π/(ω sqrt(1 - ζ_t²)) apart.
  const ContactPair pair = wallPairOf(glass());
  const double overlap = 1e-5, mu = 0.5;
  const double f_n = HertzNormal().force(pair, overlap);
  const double k_t = 8.0 * pair.shear * std::sqrt(pair.radius * overlap);
  const double omega = std::sqrt(k_t / pair.mass);
  const double normal[3] = {0, 0, -1}; // particle to wall
  for (double e : {0.9, 0.5, 0.1}) {
    INFO("e = " << e);
    std::string message;
    const auto model = MindlinCoulombDamped::create(mu, e, &message);
    REQUIRE(model);
    const double log_e = std::log(e);
    const double zeta = -std::sqrt(5.0 / 6.0) * log_e / std::sqrt(log_e * log_e + pi * pi);
    CHECK(model->dampingRatio() == Approx(zeta).epsilon(1e-14));
    CHECK(model->coefficient(pair, overlap) ==
          Approx(2.0 * zeta * std::sqrt(k_t * pair.mass)).epsilon(1e-14));

    // Velocity Verlet, dt = T/2000; the sphere's displacement x is along +x, the wall's
    // contact point moves at -ẋ relative to it, and the sphere gets -f.
    const double period = 2.0 * pi / omega, dt = period / 2000;
    const double x0 = 0.2 * mu * f_n / k_t; // well inside the Coulomb limit
    double x = x0, v = 0, xi[3] = {-x0, 0, 0}, f[3];
    const double zero[3] = {0, 0, 0};
    model->force(pair, overlap, f_n, normal, zero, dt, xi, f);
    double a = -f[0] / pair.mass;
    std::vector<double> peaks, peak_times;
    double previous_v = 0;
    for (long step = 1; step <= 4 * 2000 + 100 && peaks.size() < 4; ++step) {
      const double v_half = v + 0.5 * dt * a;
      x += dt * v_half;
      const double v_t[3] = {-v_half, 0, 0};
      model->force(pair, overlap, f_n, normal, v_t, dt, xi, f);
      REQUIRE(norm3(f) < mu * f_n); // it must stick for the oscillator to be linear
      a = -f[0] / pair.mass;
      v = v_half + 0.5 * dt * a;
      if (previous_v > 0 && v <= 0) { // a maximum of x (sampled; error ~ (ω dt)²/8 ~ 1e-6)
        peaks.push_back(x);
        peak_times.push_back(step * dt);
      }
      previous_v = v;
    }
    REQUIRE(peaks.size() >= 3);
    const int cycles = (int)peaks.size() - 1;
    const double measured = std::log(peaks.front() / peaks.back()) / cycles;
    const double expected = logDecrement(zeta);
    const double t_d = (peak_times.back() - peak_times.front()) / cycles;
    const double t_d_expected = period / std::sqrt(1 - zeta * zeta);
    INFO("log decrement " << measured << " (theory " << expected << ", error "
                          << relativeError(measured, expected) << "), damped period " << t_d
                          << " s (theory " << t_d_expected << ", error "
                          << relativeError(t_d, t_d_expected) << ")");
    // Tolerance 0.5 %: the damping sees the half-step velocity, half a step late, an error
    // first order in dt, ~ζ ω dt/2: measured 5e-5, 3e-4, 1.2e-3 at e = 0.9, 0.5, 0.1.
    // A missing factor sqrt(5/6) (9.5 % in ζ) would be caught.
    CHECK(relativeError(measured, expected) < 0.005);
    CHECK(relativeError(measured, logDecrement(zeta / std::sqrt(5.0 / 6.0))) > 0.05);
    CHECK(relativeError(t_d, t_d_expected) < 0.005);
  }
}

TEST_CASE("Tangential damping: the Coulomb limit holds for spring plus damping",
          "[unit][contact]") {
  std::string message;
  const double mu = 0.3;
  const auto model = MindlinCoulombDamped::create(mu, 0.3, &message);
  REQUIRE(model);
  const ContactPair pair = pairOf(glass(), glass());
  const double overlap = 2e-5;
  const double f_n = HertzNormal().force(pair, overlap);
  const double k_t = 8.0 * pair.shear * std::sqrt(pair.radius * overlap);
  const double gamma = model->coefficient(pair, overlap);
  const double limit = mu * f_n;
  const double normal[3] = {0, 0, 1};

  SECTION("spring below the limit, spring plus damping above it: capped") {
    // Spring 0.8 μ F_n (f = -k_t ξ along +x); damping of magnitude μ F_n against it, then with it.
    double xi[3] = {-0.8 * limit / k_t, 0, 0}, f[3];
    const double v_against[3] = {limit / gamma, 0, 0};
    model->force(pair, overlap, f_n, normal, v_against, 0.0, xi, f);
    CHECK(f[0] == Approx(-0.2 * limit).epsilon(1e-12)); // 0.8 - 1.0: sticks, not capped
    CHECK(xi[0] == -0.8 * limit / k_t);                 // spring untouched
    double xi2[3] = {-0.8 * limit / k_t, 0, 0};
    const double v_with[3] = {-limit / gamma, 0, 0};
    model->force(pair, overlap, f_n, normal, v_with, 0.0, xi2, f);
    INFO("f = " << f[0] << " N, limit " << limit << " N");
    CHECK(f[0] == Approx(limit).epsilon(1e-12));             // 1.8 μ F_n capped to μ F_n
    CHECK(k_t * norm3(xi2) == Approx(limit).epsilon(1e-12)); // spring reset to the limit
    CHECK(xi2[0] < 0);                                       // along the force: f = -k_t ξ
    // LIGGGHTS' rule (cap the spring only, 0.8 < 1: no cap) would return 1.8 μ F_n.
  }

  SECTION("random states: never above the limit; sliding leaves k_t |xi| = mu F_n") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int slid = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      double n[3], xi[3], v_t[3], f[3];
      randomUnit(rng, n);
      for (int c = 0; c < 3; ++c) {
        xi[c] = 2.0 * limit / k_t * (unit(rng) - 0.5);
        v_t[c] = 4.0 * limit / gamma * (unit(rng) - 0.5);
      }
      const double along = dot3(v_t, n);
      for (int c = 0; c < 3; ++c) v_t[c] -= along * n[c];
      const double dt = 1e-7 * unit(rng);
      model->force(pair, overlap, f_n, n, v_t, dt, xi, f);
      CHECK(norm3(f) <= limit * (1 + 1e-12));
      CHECK(std::abs(dot3(xi, n)) <= 1e-12 * norm3(xi) + 1e-30);
      if (norm3(f) >= limit * (1 - 1e-12)) {
        ++slid;
        CHECK(k_t * norm3(xi) == Approx(limit).epsilon(1e-12));
        for (int c = 0; c < 3; ++c) CHECK(f[c] == Approx(-k_t * xi[c]).margin(1e-12 * limit));
      }
    }
    CHECK(slid > 200);
  }

  SECTION("steady sliding: the force is mu F_n against the sliding velocity") {
    double xi[3] = {0, 0, 0}, f[3];
    const double v_t[3] = {0.6, -0.8, 0}; // m/s
    const double dt = 1e-7;
    for (int step = 0; step < 2000; ++step) model->force(pair, overlap, f_n, normal, v_t, dt, xi, f);
    CHECK(norm3(f) == Approx(limit).epsilon(1e-12));
    CHECK(f[0] == Approx(-0.6 * limit).epsilon(1e-9));
    CHECK(f[1] == Approx(0.8 * limit).epsilon(1e-9));
  }

  SECTION("create() refuses invalid friction and restitution") {
    for (double e : {0.0, -0.5, 1.5, std::nan("")}) {
      message.clear();
      CHECK_FALSE(MindlinCoulombDamped::create(0.3, e, &message));
      CHECK_THAT(message, Contains("tangential damping") && Contains(detail::showValue(e)) &&
                              Contains("(0, 1]"));
    }
    for (double m : {-0.1, std::numeric_limits<double>::infinity(), std::nan("")}) {
      message.clear();
      CHECK_FALSE(MindlinCoulombDamped::create(m, 0.5, &message));
      CHECK_THAT(message, Contains("friction") && Contains(detail::showValue(m)));
    }
  }
}

// ---------------------------------------------------------------------------------------
// Elastic-plastic spring-dashpot rolling resistance (ElasticPlasticRolling, rolling.h).
// ---------------------------------------------------------------------------------------
namespace {
// A glass sphere pressed on a rigid wall at overlap 1e-5 m: the Hertz force and tangent
// stiffness the rolling model reads.
struct RockingSetup {
  ContactPair pair = wallPairOf(glass());
  double overlap = 1e-5;
  double f_n = HertzNormal().force(pair, overlap);
  double k_n = HertzNormal().stiffness(pair, overlap);
  double inertia = ElasticPlasticRolling::rollingInertia(pair.mass, pair.radius);
};

struct Rocking {
  double frequency = 0;     // rad/s, from the mean spacing of upward zero crossings
  double log_decrement = 0; // from the maxima of θ
  double max_torque = 0;    // N m, largest |M_r|
};
// I_r θ̈ = M_r about y (normal z), θ(0) = θ0, θ̇(0) = 0, the spring preloaded to -k_r θ0
// (displaced and released): velocity Verlet, the model fed the half-step rate, for
// `periods` periods of sqrt(k_r/I_r) at `steps` steps each.
Rocking rock(const ElasticPlasticRolling &model, const RockingSetup &s, double theta0,
             double periods, int steps) {
  const double k_r = model.stiffness(s.pair, s.k_n);
  const double period = 2.0 * pi / std::sqrt(k_r / s.inertia), dt = period / steps;
  const double normal[3] = {0, 0, 1};
  double spring[3] = {0, -k_r * theta0, 0}, m[3];
  const double rest[3] = {0, 0, 0};
  model.torque(s.pair, s.k_n, s.f_n, s.inertia, normal, rest, 0.0, spring, m);
  double theta = theta0, omega = 0, alpha = m[1] / s.inertia;
  std::vector<double> crossings, maxima;
  double previous_theta = theta, previous_omega = 0;
  Rocking r;
  for (long step = 1; step <= (long)(periods * steps); ++step) {
    const double omega_half = omega + 0.5 * dt * alpha;
    theta += dt * omega_half;
    const double w[3] = {0, omega_half, 0};
    model.torque(s.pair, s.k_n, s.f_n, s.inertia, normal, w, dt, spring, m);
    r.max_torque = std::max(r.max_torque, norm3(m));
    alpha = m[1] / s.inertia;
    omega = omega_half + 0.5 * dt * alpha;
    if (previous_theta < 0 && theta >= 0) // linear interpolation of the crossing time
      crossings.push_back((step - 1 + previous_theta / (previous_theta - theta)) * dt);
    if (previous_omega > 0 && omega <= 0)
      maxima.push_back(theta);
    previous_theta = theta;
    previous_omega = omega;
  }
  if (crossings.size() >= 2)
    r.frequency = 2.0 * pi * (crossings.size() - 1) / (crossings.back() - crossings.front());
  if (maxima.size() >= 2)
    r.log_decrement = std::log(maxima.front() / maxima.back()) / (maxima.size() - 1);
  return r;
}
} // namespace

TEST_CASE("Rolling EPSD: elastic spring torque -k_r theta", "[unit][contact]") {
  const RockingSetup s;
  std::string message;
  const double mu_r = 0.1;
  const auto model = ElasticPlasticRolling::create(mu_r, 0.3, &message);
  REQUIRE(model);
  const double k_r = model->stiffness(s.pair, s.k_n);
  CHECK(k_r == Approx(2.25 * s.k_n * mu_r * mu_r * s.pair.radius * s.pair.radius).epsilon(1e-14));
  CHECK(s.inertia == Approx(1.4 * glass().mass * 0.01 * 0.01).epsilon(1e-14));
  CHECK(ElasticPlasticRolling::rollingInertia(1.0, 0.1, 1.0, 0.1) == Approx(0.007).epsilon(1e-14));
  const double c_r = model->dampingCoefficient(s.pair, s.k_n, s.inertia);
  CHECK(c_r == Approx(0.3 * 2.0 * std::sqrt(s.inertia * k_r)).epsilon(1e-14));
  const double limit = mu_r * s.pair.radius * s.f_n;

  // Small rotations in the tangent plane, and a twist about the normal that must be
  // ignored: the spring is -k_r θ, θ the accumulated rolling rotation, and the torque adds
  // -C_r ω_r.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double normal[3] = {0, 0, 1};
  double spring[3] = {0, 0, 0}, theta[3] = {0, 0, 0}, m[3];
  const double dt = 1e-6, rate = 0.02 * limit / k_r / dt / 100; // ~2 % of the limit in 100 steps
  for (int step = 0; step < 100; ++step) {
    const double w[3] = {rate * unit(rng), rate * unit(rng), 50 * rate * unit(rng)};
    model->torque(s.pair, s.k_n, s.f_n, s.inertia, normal, w, dt, spring, m);
    for (int c = 0; c < 2; ++c) theta[c] += w[c] * dt;
    REQUIRE(norm3(spring) < limit);
    for (int c = 0; c < 2; ++c) {
      CHECK(spring[c] == Approx(-k_r * theta[c]).epsilon(1e-10).margin(1e-14 * limit));
      CHECK(m[c] == Approx(spring[c] - c_r * w[c]).epsilon(1e-12).margin(1e-14 * limit));
    }
    CHECK(spring[2] == 0.0);
    CHECK(m[2] == 0.0);
  }
  // The spring stays in the tangent plane when the contact rolls: tilt the normal.
  const double tilted[3] = {std::sin(0.1), 0, std::cos(0.1)};
  const double still[3] = {0, 0, 0};
  model->torque(s.pair, s.k_n, s.f_n, s.inertia, tilted, still, dt, spring, m);
  CHECK(std::abs(dot3(spring, tilted)) < 1e-15 * norm3(spring));
  CHECK(std::abs(dot3(m, tilted)) < 1e-15 * norm3(spring));
}

TEST_CASE("Rolling EPSD: free rocking at sqrt(k_r/I_r), damped by eta_r", "[unit][contact]") {
  const RockingSetup s;
  std::string message;
  const double mu_r = 0.1;
  const auto elastic = ElasticPlasticRolling::create(mu_r, 0.0, &message);
  REQUIRE(elastic);
  const double k_r = elastic->stiffness(s.pair, s.k_n);
  const double omega = std::sqrt(k_r / s.inertia);
  const double limit = mu_r * s.pair.radius * s.f_n;
  const double theta0 = 0.5 * limit / k_r; // half the elastic range
  {
    const Rocking r = rock(*elastic, s, theta0, 5.25, 1000);
    INFO("rocking frequency " << r.frequency << " rad/s (theory " << omega << ", error "
                              << relativeError(r.frequency, omega) << ")");
    // Brief asks 1 %; velocity Verlet at T/1000 is off by (ω dt)²/24 ~ 2e-6.
    CHECK(relativeError(r.frequency, omega) < 0.01);
    CHECK(r.max_torque < limit); // stayed elastic
    CHECK(r.log_decrement == Approx(0.0).margin(1e-9));
    // k_r without its 2.25 would be 33 % off; I about the centre, (2/5) m R², 87 %.
    CHECK(relativeError(r.frequency, omega / 1.5) > 0.1);
  }
  for (double eta : {0.05, 0.3}) {
    INFO("eta_r = " << eta);
    const auto damped = ElasticPlasticRolling::create(mu_r, eta, &message);
    REQUIRE(damped);
    const Rocking r = rock(*damped, s, theta0, 3.25, 2000);
    const double expected = logDecrement(eta), omega_d = omega * std::sqrt(1 - eta * eta);
    INFO("log decrement " << r.log_decrement << " (theory " << expected << ", error "
                          << relativeError(r.log_decrement, expected) << "), frequency "
                          << r.frequency << " (theory " << omega_d << ", error "
                          << relativeError(r.frequency, omega_d) << ")");
    // 1 %: the dashpot sees the half-step rate, an O(η ω dt) error, ~1e-3 here.
    CHECK(relativeError(r.log_decrement, expected) < 0.01);
    CHECK(relativeError(r.frequency, omega_d) < 0.01);
    CHECK(relativeError(r.log_decrement, logDecrement(2 * eta)) > 0.1); // C_r off by 2
  }
}

TEST_CASE("Rolling EPSD: driven rotation reaches mu_r R* F_n and stays", "[unit][contact]") {
  const RockingSetup s;
  std::string message;
  const double mu_r = 0.1, eta = 0.3;
  const auto model = ElasticPlasticRolling::create(mu_r, eta, &message);
  REQUIRE(model);
  const double k_r = model->stiffness(s.pair, s.k_n);
  const double c_r = model->dampingCoefficient(s.pair, s.k_n, s.inertia);
  const double limit = mu_r * s.pair.radius * s.f_n;
  const double theta_limit = limit / k_r; // rotation at full mobilisation
  const double normal[3] = {0, 0, 1}, w[3] = {1.0, 0, 0}; // 1 rad/s about x
  const double dt = theta_limit / 1000.5; // the limit falls between steps 1000 and 1001
  double spring[3] = {0, 0, 0}, m[3], theta = 0;
  long mobilised_at = -1;
  for (long step = 1; step <= 3000; ++step) {
    model->torque(s.pair, s.k_n, s.f_n, s.inertia, normal, w, dt, spring, m);
    theta += w[0] * dt;
    if (mobilised_at < 0 && norm3(spring) >= limit * (1 - 1e-12))
      mobilised_at = step;
    if (mobilised_at < 0) { // elastic: spring -k_r θ plus the dashpot
      CHECK(spring[0] == Approx(-k_r * theta).epsilon(1e-9));
      CHECK(m[0] == Approx(-k_r * theta - c_r * w[0]).epsilon(1e-9));
    } else { // plastic: exactly the limit, against the rotation, no dashpot
      CHECK(spring[0] == Approx(-limit).epsilon(1e-12));
      CHECK(m[0] == spring[0]);
    }
    CHECK(m[1] == 0.0);
    CHECK(m[2] == 0.0);
  }
  INFO("fully mobilised at step " << mobilised_at << " (theta_limit/dt = 1000.5)");
  CHECK(mobilised_at == 1001);

  // Reversing unloads elastically with slope k_r from the limit, and the dashpot returns.
  const double back[3] = {-1.0, 0, 0};
  for (int step = 1; step <= 500; ++step) {
    model->torque(s.pair, s.k_n, s.f_n, s.inertia, normal, back, dt, spring, m);
    CHECK(spring[0] == Approx(-limit + k_r * step * dt).epsilon(1e-9));
    CHECK(m[0] == Approx(spring[0] + c_r).epsilon(1e-9));
  }
  // A smaller normal force lowers the cap at once; no normal force, no torque.
  model->torque(s.pair, s.k_n, 0.1 * s.f_n, s.inertia, normal, w, dt, spring, m);
  CHECK(norm3(spring) == Approx(0.1 * limit).epsilon(1e-12));
  CHECK(norm3(m) == Approx(0.1 * limit).epsilon(1e-12));
  model->torque(s.pair, s.k_n, -1.0, s.inertia, normal, w, dt, spring, m);
  CHECK(norm3(spring) == 0.0);
  CHECK(norm3(m) == 0.0);
}

TEST_CASE("Rolling EPSD: create() refuses invalid parameters", "[unit][contact]") {
  std::string message;
  CHECK(ElasticPlasticRolling::create(0.0, 0.0, &message));
  CHECK(ElasticPlasticRolling::create(0.2, 1.0, &message));
  for (double bad : {-0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    INFO("value " << bad);
    message.clear();
    CHECK_FALSE(ElasticPlasticRolling::create(bad, 0.3, &message));
    CHECK_THAT(message, Contains("mu_r") && Contains(detail::showValue(bad)));
    message.clear();
    CHECK_FALSE(ElasticPlasticRolling::create(0.1, bad, &message));
    CHECK_THAT(message, Contains("eta_r") && Contains(detail::showValue(bad)));
  }
}

TEST_CASE("Coarse-grain restitution by dissipation similarity", "[unit]") {
  // e_l = sqrt(1 - l (1 - e²)) (coarse_grain.h): (1 - e_l²)/l = 1 - e², the original's loss.
  for (double e : {0.5, 0.9, 0.95, 1.0})
    CHECK(dissipationSimilarRestitution(e, 1.0, nullptr).value() == Approx(e).epsilon(1e-15));
  const double e = 0.9;
  for (double l : {2.0, 3.0, 4.0, 5.0}) {
    const double e_l = dissipationSimilarRestitution(e, l, nullptr).value();
    CHECK((1.0 - e_l * e_l) / l == Approx(1.0 - e * e).epsilon(1e-14));
    CHECK(e_l < e);
  }
  CHECK(dissipationSimilarRestitution(e, 2.0, nullptr).value() == Approx(std::sqrt(0.62)).epsilon(1e-15));
  CHECK(dissipationSimilarRestitution(1.0, 16.0, nullptr).value() == 1.0); // elastic stays elastic
  // l (1 - e²) >= 1: no restitution loses that much; refused with the way out.
  std::string message;
  CHECK_FALSE(dissipationSimilarRestitution(0.5, 2.0, &message));
  CHECK_THAT(message, Contains("-dem_coarse_grain_restitution keep") && Contains("1.5"));
  CHECK_FALSE(dissipationSimilarRestitution(0.9, 6.0, nullptr)); // 6 x 0.19 = 1.14 of the energy
  CHECK_FALSE(dissipationSimilarRestitution(0.9, 0.5, nullptr));        // l < 1 is not coarse graining
}
