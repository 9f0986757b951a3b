// DemSolver's input: the options read into materials, contact models and run parameters,
// the particles made by the chosen source, and the walls.
#include "dem/dem_solver.h"
#include "core/bodies.h"
#include "dem/coarse_grain.h"
#include "dem/contact_output.h"

#include "dem/contact/time_step.h"
#include "dem/sources.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tsunagi::dem {

namespace {
const double pi = 3.14159265358979323846;
} // namespace

PairModuli PairModuli::of(const std::vector<Material> &materials, double wall_young, double wall_poisson) {
  PairModuli m;
  m.species = (PetscInt)materials.size();
  for (const Material &a : materials) {
    const ContactBody body_a{1.0, 1.0, a.young, a.poisson, a.shear};
    for (const Material &b : materials) {
      const ContactBody body_b{1.0, 1.0, b.young, b.poisson, b.shear};
      ContactPair pp;
      ContactPair::particleParticle(body_a, body_b, &pp, nullptr);
      m.young_pp.push_back(pp.young);
      m.shear_pp.push_back(pp.shear);
    }
    ContactPair pw;
    if (wall_young > 0) ContactPair::particleElasticWall(body_a, wall_young, wall_poisson, &pw, nullptr);
    else ContactPair::particleWall(body_a, &pw, nullptr);
    m.young_pw.push_back(pw.young);
    m.shear_pw.push_back(pw.shear);
  }
  return m;
}

PetscErrorCode DemSolver::readParameters(OptionRegistry &options) {
  PetscFunctionBeginUser;
  PetscInt dim = 3;
  PetscCall(options.getInt("-dem_dim", dim, "2: particles move in the x-y plane; 3", &dim, Bound::closed(2, 3)));
  dim_ = (int)dim;
  std::vector<PetscReal> domain;
  PetscCall(options.getRealArray("-dem_domain", {0, 0, 0, 0.1, 0.1, 0.1}, "m",
                                 "box of the particles: x0,y0,z0,x1,y1,z1 (faces that are not periodic are walls)",
                                 6, 6, &domain, Bound::coordinate()));
  box_.dim = dim_;
  for (int a = 0; a < 3; ++a) {
    box_.lo[a] = domain[a];
    box_.hi[a] = domain[3 + a];
    PetscCheck(box_.hi[a] > box_.lo[a], comm_, PETSC_ERR_USER_INPUT,
               "-dem_domain: the upper corner must exceed the lower one along every axis (axis %d)", a);
  }
  std::vector<std::string> periodic;
  PetscCall(options.getStringArray("-dem_periodic", "periodic axes of the particle box, all in this one option, e.g. x,z", &periodic));
  for (const std::string &axis : periodic) {
    PetscCheck(axis == "x" || axis == "y" || (axis == "z" && dim_ == 3), comm_, PETSC_ERR_USER_INPUT,
               "-dem_periodic: '%s' is not an axis (x, y%s)", axis.c_str(), dim_ == 3 ? ", z" : "");
    box_.periodic[axis[0] - 'x'] = true;
  }
  PetscCall(options.getReal("-dem_shear_rate", 0.0, "1/s",
                            "Lees-Edwards simple shear u_x = rate (y - y_middle) through the periodic y faces "
                            "(0: none; needs -dem_periodic x,y)",
                            &shear_rate_, Bound::closed(-1e6, 1e6)));
  PetscCheck(shear_rate_ == 0 || (box_.periodic[0] && box_.periodic[1]), comm_, PETSC_ERR_USER_INPUT,
             "-dem_shear_rate %g: Lees-Edwards shear slides the images across the y faces along x; make both "
             "periodic (-dem_periodic x,y%s)",
             shear_rate_, dim_ == 3 ? " or x,y,z" : "");
  PetscCheck(std::isfinite(shear_rate_), comm_, PETSC_ERR_USER_INPUT, "-dem_shear_rate must be finite");
  // Materials: each list has one value per species (a single value serves them all).
  std::vector<PetscReal> density, young, poisson, shear;
  // Denser than any material (osmium: 22.6e3) so that a species can stand for an immovable
  // body, e.g. 1000 times the others'.
  PetscCall(options.getRealArray("-dem_density", {2500}, "kg/m^3",
                                 "particle density, one per species, in [1, 1e8] (silica aerogel's is 1-3, materials "
                                 "up to 22.6e3; up to 1e8 for a body that stands for an immovable one)",
                                 1, 16, &density, Bound::closed(1, 1e8)));
  PetscCall(options.getRealArray("-dem_young", {5e6}, "Pa", "Young's modulus of the particles, one per species", 1,
                                 16, &young, Bound::modulus()));
  PetscCall(options.getRealArray("-dem_poisson", {0.45}, "", "Poisson's ratio of the particles, one per species", 1,
                                 16, &poisson, {-1.0, 0.5, true, true}));
  PetscCall(options.getRealArray("-dem_shear_modulus", {0}, "Pa",
                                 "shear modulus G of the particles, one per species, for materials given by E, G and "
                                 "nu (it sets Mindlin's tangential stiffness; 0: the isotropic E / (2 (1 + nu)))",
                                 1, 16, &shear, Bound::closed(0, 1e13)));
  // Coarse graining (the scaled-up particle model of Chan & Washino 2018, Washino et al. 2021):
  // a simulated particle of radius R stands for l³ original ones of radius R/l, at the same
  // velocity. Evaluated with the simulated geometry, Hertz-Mindlin with Tsuji damping (E, ν,
  // e, μ unchanged) already gives the inter-particle force l² F_O and the contact torque
  // l³ M_O of the similarity rules (docs/physics.md §3); the laws that are not
  // homogeneous of degree 2 in length get their factor here: the linear spring k l, the
  // constant adhesion F_ad l² (range l s_c), van der Waals A l³ (h_min and cut-off times l),
  // the capillary force γ l, the lubrication μ l (K l^n). Body forces (gravity, and drag and
  // heat exchange with the gas, evaluated by the coupling at the original diameter) go as
  // l³ with the mass.
  std::vector<PetscReal> grain;
  PetscCall(options.getRealArray("-dem_coarse_grain", {1}, "",
                                 "coarse-graining factor l, one per species: each particle stands for l^3 original "
                                 "particles of 1/l its radius (the radii given are the simulated ones)",
                                 1, 16, &grain, Bound::closed(1, 1000)));
  const size_t species = std::max({density.size(), young.size(), poisson.size(), shear.size(), grain.size()});
  for (const auto &[name, list] : {std::pair<const char *, const std::vector<PetscReal> *>{"-dem_density", &density},
                                   {"-dem_young", &young}, {"-dem_poisson", &poisson},
                                   {"-dem_shear_modulus", &shear}, {"-dem_coarse_grain", &grain}})
    PetscCheck(list->size() == 1 || list->size() == species, comm_, PETSC_ERR_USER_INPUT,
               "%s has %d values but another material list has %d: give one value per species, or one for all",
               name, (int)list->size(), (int)species);
  materials_.resize(species);
  for (size_t s = 0; s < species; ++s) {
    materials_[s].density = density[density.size() == 1 ? 0 : s];
    materials_[s].young = young[young.size() == 1 ? 0 : s];
    materials_[s].poisson = poisson[poisson.size() == 1 ? 0 : s];
    materials_[s].shear = shear[shear.size() == 1 ? 0 : s];
    materials_[s].coarse_grain = grain[grain.size() == 1 ? 0 : s];
  }
  coarse_grain_ = materials_[0].coarse_grain;
  bool uniform_grain = true;
  for (const Material &m : materials_) {
    uniform_grain = uniform_grain && m.coarse_grain == coarse_grain_;
    coarse_grained_ = coarse_grained_ || m.coarse_grain != 1.0;
  }
  if (coarse_grained_ || options.helpRequested()) {
    // Similarity gives l³ for contact torques (lever l R times force l² F); the review of
    // the model prints l²: the exponent is an option so that the test can tell which one
    // keeps the original's rotation (dem_coarse_grain.py: 3 does).
    PetscCall(options.getReal("-dem_coarse_grain_torque_exponent", torque_exponent_, "",
                              "contact torques on a coarse particle go as l^p of the original's", &torque_exponent_,
                              Bound::closed(0, 5)));
  }
  for (const Material &m : materials_) torque_factor_.push_back(std::pow(m.coarse_grain, torque_exponent_ - 3.0));
  NormalContactInput input;
  PetscCall(options.getChoice("-dem_contact_normal", "hertz", normalModelNames(), "normal contact law",
                              &input.normal));
  const NormalModelTraits normal = *normalModelTraits(input.normal); // getChoice took a registered name
  PetscCall(options.getReal("-dem_stiffness_scale", 1.0, "",
                            "reduced contact stiffness k_R/k_O (linear) or E_R/E_O (Hertz) of the stiffness and "
                            "moduli given: lengthens the contact and the DEM step (see -dem_cohesion_scaling)",
                            &stiffness_scale_, Bound::leftOpen(0, 1)));
  // An adhesive law's pull and reach come from its surface energy and E*: a reduced
  // stiffness or a coarse grain changes its sticking, and no similarity rule is derived here.
  PetscCheck(!normal.adhesive || (stiffness_scale_ == 1.0 && !coarse_grained_), comm_, PETSC_ERR_SUP,
             "-dem_contact_normal %s is adhesive: with -dem_stiffness_scale %g or -dem_coarse_grain its sticking "
             "would not be the original's (no similarity rule is derived); use the real moduli and l = 1",
             input.normal.c_str(), (double)stiffness_scale_);
  // The contact time of F = κ δ^n goes as κ^{-1/(n+1)}: k^{-1/2} (linear), E^{-2/5} (Hertz).
  contact_time_factor_ = std::pow(stiffness_scale_, -1.0 / (normal.exponent + 1.0));
  if (stiffness_scale_ != 1.0) {
    for (Material &m : materials_) m.young *= stiffness_scale_, m.shear *= stiffness_scale_;
  }
  PetscCall(options.getChoice("-dem_contact_damping", normal.default_damping, dampingModelNames(),
                              "normal damping law", &input.damping));
  // The chosen model's options (every model's with -help).
  for (const std::string &name : normalModelNames())
    if (name == input.normal || options.helpRequested())
      PetscCall(readModelOptions(options, normalModelTraits(name)->options, &input.normal_params));
  // A stiffness that is a parameter of the scene, not of the materials, is scaled here.
  input.normal_params.stiffness *= stiffness_scale_;
  if (coarse_grained_) {
    PetscCheck(uniform_grain || normal.material_stiffness, comm_, PETSC_ERR_SUP,
               "-dem_coarse_grain: species with different factors l need contacts whose stiffness comes from the "
               "materials (-dem_contact_normal hertz); a %s spring between them has no similarity rule (give one l "
               "for all)",
               input.normal.c_str());
    input.normal_params.stiffness *= coarse_grain_; // k_S = l k_O: F = k δ goes as l²
  }
  PetscCall(options.getReal("-dem_restitution", 0.9, "", "normal coefficient of restitution",
                            &input.restitution, Bound::leftOpen(0, 1)));
  std::string message;
  if (coarse_grained_ || options.helpRequested()) {
    // Same e, or the e that dissipates the originals' granular energy at their rate
    // (coarse_grain.h): fewer, larger particles collide l times less often per unit mass.
    std::string rule;
    PetscCall(options.getChoice("-dem_coarse_grain_restitution", "keep", {"keep", "dissipation"},
                                "restitution of coarse particles: the original's (keep), or sqrt(1 - l (1 - e^2)), "
                                "which keeps kinetic theory's collisional dissipation per unit volume (dissipation)",
                                &rule));
    if (rule == "dissipation") {
      PetscCheck(uniform_grain, comm_, PETSC_ERR_SUP,
                 "-dem_coarse_grain_restitution dissipation needs one -dem_coarse_grain factor for all species (the "
                 "rule for a pair of different l is not derived)");
      const std::optional<double> scaled = dissipationSimilarRestitution(input.restitution, coarse_grain_, &message);
      PetscCheck(scaled, comm_, PETSC_ERR_USER_INPUT, "%s", message.c_str());
      input.restitution = *scaled;
    }
  }
  std::optional<NormalContact> contact = createNormalContact(input, &message);
  PetscCheck(contact, comm_, PETSC_ERR_USER_INPUT, "%s", message.c_str());
  contact_ = std::make_unique<NormalContact>(*contact);
  PetscReal wall_young = 0, wall_poisson = 0.3;
  PetscCall(options.getReal("-dem_wall_young", wall_young, "Pa", "Young's modulus of the walls (0: rigid)",
                            &wall_young, Bound::closed(0, 1e13)));
  if (wall_young > 0 || options.helpRequested())
    PetscCall(options.getReal("-dem_wall_poisson", wall_poisson, "", "Poisson's ratio of the walls", &wall_poisson,
                              {-1.0, 0.5, true, true}));
  if (wall_young > 0) wall_young *= stiffness_scale_; // a rigid wall (0) stays rigid
  moduli_ = PairModuli::of(materials_, wall_young, wall_poisson);
  wall_young_ = wall_young;
  wall_poisson_ = wall_poisson;

  PetscCall(readTangential(options, input.normal, normal));

  std::string cohesion;
  PetscCall(readCohesion(options, uniform_grain, &cohesion));
  PetscCall(readRolling(options));
  // Per-contact state: the tangential law's (its stateSize()), then the rolling model's (3: epsd's spring),
  // then the liquid bridge's volume (1; kept while the bridge spans a gap).
  rolling_offset_ = tangential_ ? tangentialStateSize(*tangential_) : 0;
  history_width_ = rolling_offset_ + (rolling_ ? rollingStateSize(*rolling_) : 0);
  bridge_offset_ = history_width_;
  if (bridge_) history_width_ += 1;
  // An adhesive law needs to know which pairs have touched: the history's flag, one real wide.
  if (contact_->adhesive()) {
    PetscCheck(!cohesion_ && !bridge_, comm_, PETSC_ERR_SUP,
               "-dem_cohesion with an adhesive normal law (-dem_contact_normal): the law already holds the "
               "contact's adhesion; use -dem_cohesion none");
    history_width_ = std::max<PetscInt>(history_width_, 1);
  }
  if (history_width_ > 0 || options.helpRequested())
    PetscCall(options.getInt("-dem_history_slots", history_slots_,
                             "contacts with history (friction, rolling spring, liquid bridge) one particle can "
                             "remember at once",
                             &history_slots_, Bound::closed(1, 64)));

  PetscBool agglomerates = cohesion != "none" ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(options.getBool("-dem_agglomerates", agglomerates,
                            "find the agglomerates (groups joined by contacts and liquid bridges) for the particle "
                            "output and monitor.csv (default: with -dem_cohesion)",
                            &agglomerates));
  agglomerates_ = agglomerates == PETSC_TRUE;
  PetscBool stress = shear_rate_ != 0 ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(options.getBool("-dem_stress", stress,
                            "the stress tensor of the particles (kinetic + contact, over the box) in monitor.csv "
                            "(default: with -dem_shear_rate; a fully periodic box)",
                            &stress));
  stress_ = stress == PETSC_TRUE;
  std::string pair_kernel;
  PetscCall(options.getChoice("-dem_pair_kernel", "batched", {"batched", "scalar"},
                              "how the particle-particle contact forces are computed: in batches, by a loop that "
                              "vectorizes (batched; used for the normal laws with or without a tangential law, and "
                              "scalar where cohesion, liquid bridges, rolling resistance, -dem_stress or "
                              "-dem_contact_tangential mindlin_deresiewicz is on), or "
                              "one contact at a time (scalar). Both give the same forces to round-off",
                              &pair_kernel));
  batched_pairs_ = pair_kernel == "batched";
  PetscBool hold = PETSC_FALSE;
  PetscCall(options.getBool("-dem_hold_particles", hold,
                            "the particles stay where they are with zero velocity (a fixed bed, e.g. for the "
                            "pressure drop of a packed bed): forces act on them but are not integrated",
                            &hold));
  hold_ = hold == PETSC_TRUE;
  std::vector<PetscReal> g;
  PetscCall(options.getRealArray("-gravity", {0, -9.81, 0}, "m/s^2", "gravitational acceleration (at most 1e5 m/s^2 "
                                 "along an axis, a lab centrifuge's)", 3, 3, &g, Bound::closed(-1e5, 1e5)));
  for (int a = 0; a < 3; ++a) gravity_[a] = g[a];
  if (dim_ == 2) gravity_[2] = 0;
  PetscCall(options.getReal("-dem_skin", 0.0, "m",
                            "neighbour-list skin (0: chosen at each list build from the fastest particle and the "
                            "step, between a tenth and half of the largest diameter)",
                            &skin_fixed_, Bound::lengthOrZero()));
  PetscCall(options.getReal("-dem_dt_fraction", dt_fraction_, "",
                            "largest time step as a fraction of the shortest contact time", &dt_fraction_,
                            Bound::leftOpen(0, 0.2)));
  PetscCall(options.getReal("-dem_impact_speed", impact_speed_, "m/s",
                            "smallest closing speed the DEM step is sized for with Hertz contacts: every step is "
                            "-dem_dt_fraction of the Hertz contact time 2.87 (m*^2/(R* E*^2 v))^(1/5) at v = the "
                            "larger of this and the fastest closing speed then (twice the fastest particle's speed "
                            "for a pair, its speed for a wall). Give the fastest impact the run will meet (e.g. a "
                            "jet's particle speed) so that an impact faster than the particles are now is resolved "
                            "too; the step goes as v^(-1/5). No effect with -dem_contact_normal linear",
                            &impact_speed_, Bound::leftOpen(0, 1e4)));
  // Strongly damped Tsuji contacts need a finer step for their restitution than for
  // stability: measured through the executable (Chung & Ooi test 3), e = 0.1 rebounds 6 %
  // high at 1/20 of the contact time, e = 0.2 1.35 % high at 1/100, within 0.4 % at 1/200;
  // e = 0.49 on a wall 2.2 % low at 1/20: the error's sign depends on e.
  if (std::holds_alternative<TsujiDamping>(contact_->damping) && input.restitution < 0.5 && dt_fraction_ > 0.01 &&
      !options.helpRequested())
    PetscCall(PetscPrintf(comm_,
                          "tsunagi: warning: with Tsuji damping and e = %g, -dem_dt_fraction %g makes the rebound "
                          "restitution come out several %% off (6 %% high for e = 0.1 at 0.05, 2 %% low for e = 0.49); "
                          "-dem_dt_fraction 0.005 gives it within 0.4 %%\n",
                          (double)input.restitution, (double)dt_fraction_));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::makeParticles(OptionRegistry &options, std::vector<NewParticle> *particles) {
  PetscFunctionBeginUser;
  std::string kind, message;
  PetscCall(options.getChoice("-dem_source", "lattice", {"lattice", "random", "file"},
                              "how the initial particles are made", &kind));
  std::vector<ParticleSeed> seeds;
  Region region;
  region.dim = dim_;
  for (int a = 0; a < 3; ++a) region.lo[a] = box_.lo[a], region.hi[a] = box_.hi[a];
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  if (kind == "file") {
    std::string path;
    PetscCall(options.getString("-dem_source_file", "", "CSV file with columns x,y,z,r[,vx,vy,vz,wx,wy,wz,species] (m, m/s, rad/s)", &path));
    PetscCheck(!path.empty(), comm_, PETSC_ERR_USER_INPUT, "-dem_source file needs -dem_source_file PATH");
    PetscCheck(fileSource(path, &seeds, &message), comm_, PETSC_ERR_USER_INPUT, "%s", message.c_str());
  } else {
    std::vector<PetscReal> r, parameters;
    PetscCall(options.getRealArray("-dem_source_region", {}, "m",
                                   "region filled by the source: x0,y0,z0,x1,y1,z1 (default: the box)", 6, 6, &r,
                                   Bound::coordinate()));
    if (r.size() == 6)
      for (int a = 0; a < 3; ++a) region.lo[a] = r[a], region.hi[a] = r[3 + a];
    std::string distribution;
    PetscCall(options.getChoice("-dem_size_distribution", "mono", SizeDistribution::kindNames(),
                                "particle diameter distribution", &distribution));
    PetscCall(options.getRealArray("-dem_size_parameters", {0.002}, "m",
                                   "parameters of the size distribution (mono: d)", 1, 64, &parameters,
                                   Bound::closed(0, 2e4)));
    SizeDistribution sizes;
    PetscCheck(SizeDistribution::parse(distribution, parameters, &sizes, &message), comm_, PETSC_ERR_USER_INPUT,
               "-dem_size_parameters: %s", message.c_str());
    PetscInt seed = 1;
    PetscCall(options.getInt("-dem_seed", seed, "seed of the random numbers of the source", &seed,
                             Bound::nonNegative()));
    PetscInt count = 0;
    PetscCall(options.getInt("-dem_source_count", count,
                             "exactly this many particles from the lattice or random source (0: fill the region). "
                             "lattice: its first sites in layers from the bottom up (against gravity; along y "
                             "without), each layer x fastest; random: that many in the whole region, instead of "
                             "-dem_solid_fraction (refused if they cannot fit)",
                             &count, Bound::nonNegative()));
    if (kind == "lattice") {
      PetscReal gap = 0.05;
      PetscCall(options.getReal("-dem_lattice_gap", gap, "", "lattice spacing = d_max (1 + gap)", &gap,
                                Bound::closed(0, 1e3)));
      const bool made = count > 0 ? latticeSourceCount(region, sizes, gap, (uint64_t)seed, (long)count, verticalAxis(),
                                                       upIsHigh(), &seeds, &message)
                                  : latticeSource(region, sizes, gap, (uint64_t)seed, &seeds, &message);
      PetscCheck(made, comm_, PETSC_ERR_USER_INPUT, "%s%s", message.c_str(),
                 count > 0 ? " (-dem_source_count, -dem_source_region, -dem_lattice_gap)" : "");
    } else if (count > 0 && !options.helpRequested()) {
      PetscBool fraction_given;
      PetscCall(PetscOptionsHasName(nullptr, nullptr, "-dem_solid_fraction", &fraction_given));
      PetscCheck(!fraction_given, comm_, PETSC_ERR_USER_INPUT,
                 "-dem_source random: give -dem_source_count or -dem_solid_fraction, not both");
      PetscCheck(randomPackingCount(region, sizes, (long)count, (uint64_t)seed, &seeds, &message), comm_,
                 PETSC_ERR_USER_INPUT, "%s (-dem_source_count, -dem_source_region)", message.c_str());
    } else {
      PetscReal fraction = 0.2;
      PetscCall(options.getReal("-dem_solid_fraction", fraction, "", "target solid fraction of the random packing",
                                &fraction, Bound::leftOpen(0, 1)));
      PetscCheck(randomPackingSource(region, sizes, fraction, (uint64_t)seed, &seeds, &message), comm_,
                 PETSC_ERR_USER_INPUT, "%s", message.c_str());
    }
  }
  if (kind != "file" || options.helpRequested()) {
    PetscInt species = 0;
    PetscCall(options.getInt("-dem_source_species", species, "species of the particles a lattice or random source makes",
                             &species, Bound::closed(0, (PetscInt)materials_.size() - 1)));
    for (ParticleSeed &s : seeds) s.species = (int)species;
  }
  for (size_t q = 0; q < seeds.size(); ++q)
    PetscCheck(seeds[q].species < (int)materials_.size(), comm_, PETSC_ERR_USER_INPUT,
               "Initial particles: particle %d is of species %d, but %d species are defined (-dem_density, "
               "-dem_young and -dem_poisson give one value per species, numbered from 0)",
               (int)q + 1, seeds[q].species, (int)materials_.size());
  std::vector<PetscReal> v0;
  PetscCall(options.getRealArray("-dem_initial_velocity", {0, 0, 0}, "m/s",
                                 "velocity added to every initial particle", 3, 3, &v0, Bound::velocity()));
  // A particle may straddle a periodic face (its centre must be inside). Overlaps through
  // periodic images are not checked here: they start as contacts.
  double r_max = 0;
  double r_min = INFINITY;
  for (const ParticleSeed &s : seeds) r_max = std::max(r_max, s.radius), r_min = std::min(r_min, s.radius);
  if (bridge_ && !seeds.empty()) PetscCall(setBridgeLimits(r_min, r_max));
  Region box_region;
  box_region.dim = dim_;
  for (int a = 0; a < 3; ++a) {
    const double margin = box_.periodic[a] ? r_max : 0.0;
    box_region.lo[a] = box_.lo[a] - margin;
    box_region.hi[a] = box_.hi[a] + margin;
  }
  // A settled bed read back from a file overlaps a little where it rests; anything more is
  // a mistake in the file (or its units) that would start with huge forces.
  PetscReal tolerance = 1e-6;
  PetscCall(options.getReal("-dem_source_overlap", tolerance, "",
                            "largest overlap of the initial particles with each other, a box face or a wall, "
                            "relative to the radius (e.g. 0.05 for a settled bed read from a file)",
                            &tolerance, Bound::closed(0, 0.2)));
  PetscCheck(checkSeeds(seeds, box_region, tolerance, &message), comm_, PETSC_ERR_USER_INPUT,
             "Initial particles: %s%s", message.c_str(),
             tolerance < 0.2 ? " (-dem_source_overlap sets how much overlap is accepted)" : "");
  PetscCall(checkSeedsClearOfWalls(seeds, tolerance, r_max)); // nor may they overlap a wall by more
  // Every rank made the same seeds; rank 0 adds them and migration distributes them.
  particles->clear();
  if (rank == 0)
    for (const ParticleSeed &s : seeds) {
      NewParticle p;
      for (int a = 0; a < 3; ++a) p.position[a] = s.x[a], p.velocity[a] = s.v[a] + v0[a];
      for (int a = 0; a < 3; ++a) p.angular_velocity[a] = s.w[a];
      if (dim_ == 2) p.velocity[2] = 0, p.angular_velocity[0] = p.angular_velocity[1] = 0;
      p.radius = s.radius;
      p.species = s.species;
      p.mass = 4.0 / 3.0 * pi * s.radius * s.radius * s.radius * materials_[(size_t)s.species].density;
      particles->push_back(p);
    }
  r_max_ = r_max;
  PetscCall(checkSkin(r_max));
  // The ghost width is fixed at the smallest skin until the decomposition is known; then
  // fitSkinRange() widens it as far as the blocks allow.
  skin_min_ = skin_max_ = skin_ = skin_fixed_ > 0 ? skin_fixed_ : 0.2 * r_max;
  ghost_width_ = 2 * r_max + listRange() + skin_;
  PetscFunctionReturn(0);
}

namespace {

// The solid bodies of -body<N>_* (core/bodies.h) as walls for the particles: a box as a box
// wall, a cylinder as a closed rod (an endless one spans the search box), moving with the body
// (DemSolver::moveBodyWalls), a sphere as a solid ball, and a mesh as a mesh wall (MeshWalls::read).
PetscErrorCode addBodyWalls(OptionRegistry &options, MPI_Comm comm, int dim, const SearchBox &box,
                            std::vector<BoxWall> *boxes, std::vector<CylinderWall> *cylinders,
                            std::vector<SphereWall> *spheres, std::vector<BodyWall> *body_walls,
                            std::vector<BodySpec> *mesh_bodies) {
  PetscFunctionBeginUser;
  std::vector<BodySpec> bodies;
  PetscCall(readBodies(options, comm, dim, &bodies));
  double span = 0; // longer than any line through the search box
  for (int a = 0; a < 3; ++a) span += box.hi[a] - box.lo[a];
  // The body's record: its wall of `kind` is number `index` of its kind, at `base` at shift 0.
  auto record = [&](const BodySpec &b, BodyWall::Kind kind, size_t index, const std::array<double, 3> &base) {
    BodyWall wall;
    wall.kind = kind;
    wall.index = index;
    wall.spec = b;
    wall.base_lo = base;
    body_walls->push_back(wall);
    return (int)body_walls->size() - 1;
  };
  for (const BodySpec &b : bodies) {
    if (b.shape == BodySpec::Shape::Sphere) {
      PetscCheck(dim == 3, comm, PETSC_ERR_SUP,
                 "Body %d is a sphere in a 2D scene: its section is a circle; use a cylinder (about z)", b.number);
      SphereWall w;
      w.centre = b.centre;
      w.radius = b.radius;
      w.body = record(b, BodyWall::Kind::Sphere, spheres->size(), w.centre);
      spheres->push_back(w);
      continue;
    }
    if (b.shape == BodySpec::Shape::Mesh) { // a mesh wall (MeshWalls::read)
      mesh_bodies->push_back(b);
      continue;
    }
    if (b.shape == BodySpec::Shape::Box) {
      BoxWall w;
      w.lo = b.lo;
      w.hi = b.hi;
      w.body = record(b, BodyWall::Kind::Box, boxes->size(), w.lo);
      body_walls->back().base_hi = w.hi;
      boxes->push_back(w);
      continue;
    }
    CylinderWall w;
    w.axis = b.axis;
    w.radius = b.radius;
    w.inside = false;
    w.omega = b.spin;
    w.point = b.centre;
    w.length = b.length;
    const double extent = dim == 2 ? span + 2.0 : b.length > 0 ? b.length : 2 * span + 2.0;
    if (dim == 2 || b.length == 0) {
      const double s = dim == 2 ? b.centre[2] - box.lo[2] + 1.0 : 0.5 * extent;
      for (int a = 0; a < 3; ++a) w.point[(size_t)a] = b.centre[(size_t)a] - s * b.axis[(size_t)a];
      w.length = extent;
    }
    w.body = record(b, BodyWall::Kind::Cylinder, cylinders->size(), w.point);
    cylinders->push_back(w);
  }
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode DemSolver::readWalls(OptionRegistry &options) {
  PetscFunctionBeginUser;
  // The faces of the box that are not periodic.
  for (int a = 0; a < dim_; ++a) {
    if (box_.periodic[a]) continue;
    for (int high = 0; high < 2; ++high) {
      PlaneWall w;
      w.point = {box_.lo[0], box_.lo[1], box_.lo[2]};
      w.normal = {0, 0, 0};
      if (high) w.point[a] = box_.hi[a];
      w.normal[a] = high ? -1.0 : 1.0;
      planes_.push_back(w);
    }
  }
  box_faces_ = planes_.size();
  std::vector<PetscReal> values;
  PetscCall(options.getRealArray("-dem_wall_planes", {}, "m",
                                 "more plane walls, 6 numbers each, all planes in this one option: a point x,y,z and a normal "
                                 "towards the particles nx,ny,nz",
                                 0, 6 * 64, &values, Bound::coordinate()));
  PetscCheck(values.size() % 6 == 0, comm_, PETSC_ERR_USER_INPUT,
             "-dem_wall_planes takes 6 numbers per plane (point x,y,z, normal nx,ny,nz); %d given",
             (int)values.size());
  for (size_t q = 0; q < values.size(); q += 6) {
    PlaneWall w;
    double length = 0;
    for (int c = 0; c < 3; ++c) {
      w.point[c] = values[q + c];
      w.normal[c] = c < dim_ ? values[q + 3 + c] : 0.0;
      length += w.normal[c] * w.normal[c];
    }
    length = std::sqrt(length);
    PetscCheck(length > 0 && std::isfinite(length), comm_, PETSC_ERR_USER_INPUT,
               "-dem_wall_planes: plane %d has no normal%s", (int)(q / 6) + 1,
               dim_ == 2 ? " in the x-y plane" : "");
    for (int c = 0; c < 3; ++c) w.normal[c] /= length;
    planes_.push_back(w);
  }
  PetscCall(options.getRealArray("-dem_wall_boxes", {}, "m",
                                 "solid box obstacles, 6 numbers each, all boxes in this one option: corners x0,y0,z0,x1,y1,z1",
                                 0, 6 * 64, &values, Bound::coordinate()));
  PetscCheck(values.size() % 6 == 0, comm_, PETSC_ERR_USER_INPUT,
             "-dem_wall_boxes takes 6 numbers per box (x0,y0,z0,x1,y1,z1); %d given", (int)values.size());
  for (size_t q = 0; q < values.size(); q += 6) {
    BoxWall b;
    for (int c = 0; c < 3; ++c) {
      b.lo[c] = values[q + c];
      b.hi[c] = values[q + 3 + c];
      PetscCheck(c >= dim_ || b.hi[c] > b.lo[c], comm_, PETSC_ERR_USER_INPUT,
                 "-dem_wall_boxes: box %d has x1 <= x0 along %c", (int)(q / 6) + 1, 'x' + c);
    }
    if (dim_ == 2) b.lo[2] = -INFINITY, b.hi[2] = INFINITY; // a 2D box is a prism across the plane
    boxes_.push_back(b);
  }
  PetscCall(options.getRealArray("-dem_wall_cylinders", {}, "",
                                 "cylinder walls, 10 numbers each, all cylinders in this one option: a point on the axis (where it starts) px,py,pz "
                                 "(m), the axis ax,ay,az, radius R (m), length L (m) along the axis, 1 for particles "
                                 "inside (a drum, ends open) or 0 outside (a rod, ends closed), and its rotation rate "
                                 "about the axis (rad/s, right-handed)",
                                 0, 10 * 64, &values, Bound::coordinate()));
  PetscCheck(values.size() % 10 == 0, comm_, PETSC_ERR_USER_INPUT,
             "-dem_wall_cylinders takes 10 numbers per cylinder (px,py,pz,ax,ay,az,R,L,inside,omega); %d given",
             (int)values.size());
  for (size_t q = 0; q < values.size(); q += 10) {
    const int number = (int)(q / 10) + 1;
    CylinderWall w;
    double length = 0;
    for (int c = 0; c < 3; ++c) {
      w.point[c] = values[q + c];
      w.axis[c] = values[q + 3 + c];
      length += w.axis[c] * w.axis[c];
    }
    length = std::sqrt(length);
    PetscCheck(length > 0 && std::isfinite(length), comm_, PETSC_ERR_USER_INPUT,
               "-dem_wall_cylinders: cylinder %d has no axis direction", number);
    for (double &a : w.axis) a /= length;
    w.radius = values[q + 6];
    w.length = values[q + 7];
    w.omega = values[q + 9];
    PetscCheck(w.radius > 0 && w.length > 0 && std::isfinite(w.radius) && std::isfinite(w.length), comm_,
               PETSC_ERR_USER_INPUT, "-dem_wall_cylinders: cylinder %d needs a radius and a length > 0 (m)", number);
    PetscCheck(values[q + 8] == 0 || values[q + 8] == 1, comm_, PETSC_ERR_USER_INPUT,
               "-dem_wall_cylinders: cylinder %d: the 9th number is 1 (particles inside) or 0 (outside), not %g",
               number, values[q + 8]);
    PetscCheck(std::isfinite(w.omega), comm_, PETSC_ERR_USER_INPUT,
               "-dem_wall_cylinders: cylinder %d: the rotation rate must be finite", number);
    w.inside = values[q + 8] == 1;
    if (dim_ == 2) { // a circle in the x-y plane: the axis is z, the length spans the slab
      PetscCheck(std::fabs(w.axis[2]) == 1, comm_, PETSC_ERR_USER_INPUT,
                 "-dem_wall_cylinders: cylinder %d: in 2D the axis is z (0,0,1)", number);
      if (w.axis[2] < 0) w.axis[2] = 1, w.omega = -w.omega; // the same turning, about +z
      w.point[2] = box_.lo[2] - 1.0;
      w.length = box_.hi[2] - box_.lo[2] + 2.0;
    }
    cylinders_.push_back(w);
  }
  std::vector<BodySpec> mesh_bodies;
  PetscCall(addBodyWalls(options, comm_, dim_, box_, &boxes_, &cylinders_, &spheres_, &body_walls_, &mesh_bodies));
  PetscCall(meshes_.read(options, comm_, dim_, mesh_bodies));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
