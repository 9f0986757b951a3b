// The particles' heat (docs/design.md §7, docs/physics.md §5): heat capacities and initial
// temperatures, conduction through the contacts (Batchelor-O'Brien, optionally rough) and
// through the gas between near particles (Cheng, Yu & Zulli's model B), the walls'
// temperatures, and the thermal diagnostics.
#include "dem/contact_loops.h"

#include "core/expression.h"
#include "core/expression_samples.h"
#include "core/heat_patches.h"

#include <algorithm>
#include <numeric>
#include <cmath>
#include <limits>

namespace tsunagi::dem {

namespace {
const double kNoTemperature = std::numeric_limits<double>::quiet_NaN();
} // namespace

PetscErrorCode DemSolver::readThermalParameters(OptionRegistry &options, const DemEmbedding &embedding,
                                                std::vector<NewParticle> *particles) {
  PetscFunctionBeginUser;
  // Each particle's heat rates at the last step, W, carried with it to the output: through
  // its contacts and walls (conductHeat), and from the gas (set by the coupling).
  conductive_rate_field_ = (int)scalar_fields_.size();
  scalar_fields_.push_back("conductive_heat_rate");
  if (embedding.gas_conductivity > 0) {
    convective_rate_field_ = (int)scalar_fields_.size();
    scalar_fields_.push_back("convective_heat_rate");
  }
  const size_t species = materials_.size();
  // One value per species, or one for all.
  auto perSpecies = [&](const char *name, const std::vector<PetscReal> &list) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCheck(list.size() == 1 || list.size() == species, comm_, PETSC_ERR_USER_INPUT,
               "%s has %d values but %d species are defined: give one value per species, or one for all", name,
               (int)list.size(), (int)species);
    PetscFunctionReturn(0);
  };
  std::vector<PetscReal> capacity;
  PetscCall(options.getRealArray("-dem_heat_capacity", {840}, "J/(kg K)",
                                 "specific heat capacity of the particles, one per species (840: glass; materials "
                                 "up to 14.3e3, hydrogen's: larger, up to 1e9, holds a particle's temperature; smaller, down to 1e-3, "
                                 "makes a particle follow its surroundings)",
                                 1, 16, &capacity, Bound::closed(1e-3, 1e9)));
  PetscCall(perSpecies("-dem_heat_capacity", capacity));
  for (size_t s = 0; s < species; ++s) materials_[s].heat_capacity = capacity[capacity.size() == 1 ? 0 : s];
  std::string text = "293.15", error;
  PetscCall(options.getString("-dem_initial_temperature", text,
                              "initial particle temperature (K): a number or an expression of x,y,z (m)", &text));
  Expression initial;
  PetscCheck(Expression::compile(text, initial, error), comm_, PETSC_ERR_USER_INPUT, "-dem_initial_temperature: %s",
             error.c_str());
  // Temperatures are absolute. The particles are on rank 0 only: the refusal is collective.
  const ExpressionCheck check = {"-dem_initial_temperature", &initial, "a temperature", "K", Bound::temperature(), 3};
  BadSample bad;
  for (NewParticle &p : *particles) {
    double &temperature = p.scalars[(size_t)temperature_field_];
    temperature = initial.evaluate(p.position[0], p.position[1], p.position[2], 0.0);
    noteSample(check, p.position.data(), 0.0, temperature, &bad);
  }
  PetscCall(refuseBadSample(comm_, check, bad));
  if (moisture_field_ >= 0) {
    double moisture = 0;
    PetscCall(options.getReal("-dem_initial_moisture", moisture, "kg/kg",
                              "initial moisture of every particle: kg of water per kg of particle mass", &moisture,
                              Bound::closed(0, 100)));
    for (NewParticle &p : *particles) p.scalars[(size_t)moisture_field_] = moisture;
  }
  std::string law;
  PetscCall(options.getChoice("-dem_conduction", "batchelor_obrien", {"batchelor_obrien", "none"},
                              "heat conduction through particle-particle contacts", &law));
  if (law == "none" && !options.helpRequested()) PetscFunctionReturn(0);
  std::vector<PetscReal> conductivity, real_young;
  PetscCall(options.getRealArray("-dem_conductivity", {1.0}, "W/(m K)",
                                 "thermal conductivity of the particles, one per species (1.0: glass)", 1, 16,
                                 &conductivity, Bound::leftOpen(0, 1e6)));
  PetscCall(perSpecies("-dem_conductivity", conductivity));
  std::vector<PetscReal> simulated;
  for (const Material &m : materials_) simulated.push_back(m.young / stiffness_scale_); // the unscaled modulus
  PetscCall(options.getRealArray("-dem_real_young", simulated, "Pa",
                                 "Young's modulus of the real particles, one per species, for the contact radius "
                                 "of the conduction when the motion uses a softer -dem_young (default: -dem_young, before "
                                 "-dem_stiffness_scale)",
                                 1, 16, &real_young, Bound::modulus()));
  PetscCall(perSpecies("-dem_real_young", real_young));
  std::string rule;
  PetscCall(options.getChoice("-dem_conduction_radius", "real_stiffness", contactRadiusRuleNames(),
                              "contact radius of the conduction: from the contact force with the real modulus "
                              "(Sakurai et al. 2009), or from the simulated overlap; the gas conduction's gap "
                              "follows (the real overlap a^2/R*)",
                              &rule));
  conduction_ = std::make_unique<BatchelorOBrien>();
  conduction_->rule = rule == "overlap" ? ContactRadiusRule::Overlap : ContactRadiusRule::RealStiffness;
  std::vector<Material> real = materials_;
  for (size_t s = 0; s < species; ++s) {
    materials_[s].conductivity = conductivity[conductivity.size() == 1 ? 0 : s];
    materials_[s].real_young = real_young[real_young.size() == 1 ? 0 : s];
    real[s].young = materials_[s].real_young;
  }
  real_moduli_ = PairModuli::of(real, wall_young_, wall_poisson_); // the walls' modulus is taken as real
  PetscCall(readWallTemperatures(options, embedding.gas_conductivity > 0));
  PetscCall(readRoughSpots(options));
  PetscCall(readGasConduction(options, embedding));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::readWallTemperatures(OptionRegistry &options, bool with_gas) {
  PetscFunctionBeginUser;
  // The walls' names: box faces by side, the others by kind and number (from 1, as given).
  std::vector<std::string> names;
  for (size_t k = 0; k < planes_.size(); ++k) {
    if (k >= box_faces_) {
      names.push_back("plane" + std::to_string(k - box_faces_ + 1));
      continue;
    }
    int axis = 0;
    while (planes_[k].normal[(size_t)axis] == 0) ++axis;
    names.push_back(std::string(1, (char)('x' + axis)) + (planes_[k].normal[(size_t)axis] > 0 ? "lo" : "hi"));
  }
  const size_t first_box = names.size(), first_cylinder = first_box + boxes_.size();
  const size_t first_sphere = first_cylinder + cylinders_.size();
  for (size_t k = 0; k < boxes_.size(); ++k) names.push_back("box" + std::to_string(k + 1));
  for (size_t k = 0; k < cylinders_.size(); ++k) names.push_back("cylinder" + std::to_string(k + 1));
  const size_t patch_walls = names.size(); // the thermal patches' walls: not the spheres' or the meshes'
  names.resize(names.size() + spheres_.size()); // a sphere is always a body's (named below)
  auto wallOf = [&](const BodyWall &b) {
    return (b.kind == BodyWall::Kind::Cylinder ? first_cylinder
            : b.kind == BodyWall::Kind::Sphere ? first_sphere
                                               : first_box) +
           b.index;
  };
  for (const BodyWall &b : body_walls_) names[wallOf(b)] = b.spec.name;
  for (size_t k = 0; k < meshes_.count(); ++k)
    names.resize(names.size() + meshes_.mesh(k).vertices.size(), meshes_.mesh(k).name);
  PetscBool wall_given = PETSC_FALSE;
  // Optional: a resolved case.opts must not switch wall conduction on by echoing a default.
  PetscReal every = 0;
  PetscCall(options.getOptionalReal("-dem_wall_temperature", "K",
                                    "temperature of every wall (plane, box, box face, cylinder, mesh), which then conducts "
                                    "heat to the particles touching it (default: walls do not conduct)",
                                    &every, &wall_given, Bound::temperature()));
  wall_temperature_.assign(names.size(), wall_given ? every : kNoTemperature);
  own_wall_of_.assign(names.size(), -1);
  std::vector<std::string> own;
  PetscCall(options.getStringArray("-dem_wall_temperatures",
                                   "walls with a temperature of their own, NAME:T (K) each, all in this one option: NAME a box face "
                                   "(xlo, xhi, ylo, yhi, zlo, zhi, if not periodic) or planeN, boxN, cylinderN, "
                                   "numbered from 1 in the order of -dem_wall_planes, -dem_wall_boxes, "
                                   "-dem_wall_cylinders, meshN (-dem_wall_meshN_file), or a body's label (-body<N>_name); the other walls take "
                                   "-dem_wall_temperature if given, else do not conduct; the heat through each goes to "
                                   "the monitor (wall_heat_NAME)",
                                   &own));
  std::string known; // each name once (a mesh's triangles share theirs)
  for (size_t w = 0; w < names.size(); ++w)
    if (w == 0 || names[w] != names[w - 1]) known += (known.empty() ? "" : ", ") + names[w];
  for (const std::string &entry : own) {
    const size_t colon = entry.find(':');
    const std::string name = entry.substr(0, colon);
    const auto found = std::find(names.begin(), names.end(), name);
    PetscCheck(colon != std::string::npos && found != names.end(), comm_, PETSC_ERR_USER_INPUT,
               "-dem_wall_temperatures '%s': give NAME:T with NAME one of this scene's walls (%s)", entry.c_str(),
               known.empty() ? "none" : known.c_str());
    PetscCheck(std::find(own_wall_names_.begin(), own_wall_names_.end(), name) == own_wall_names_.end(), comm_,
               PETSC_ERR_USER_INPUT, "-dem_wall_temperatures names the wall %s twice", name.c_str());
    char *end = nullptr;
    const std::string value = entry.substr(colon + 1);
    const double t = std::strtod(value.c_str(), &end);
    PetscCheck(!value.empty() && end && *end == '\0' && std::isfinite(t) && t > 0, comm_, PETSC_ERR_USER_INPUT,
               "-dem_wall_temperatures '%s': the temperature must be a number of kelvin > 0", entry.c_str());
    std::vector<size_t> walls; // one, or a mesh's triangles (consecutive)
    for (size_t w = (size_t)(found - names.begin()); w < names.size() && names[w] == name; ++w) walls.push_back(w);
    holdWalls(name, walls, t);
  }
  // A held body (-body<N>_temperature) conducts at its temperature, unless named above; a mesh
  // body through all its triangles.
  auto named = [&](const std::string &name) {
    return std::find(own_wall_names_.begin(), own_wall_names_.end(), name) != own_wall_names_.end();
  };
  for (const BodyWall &b : body_walls_)
    if (b.spec.heated() && !named(b.spec.name)) holdWalls(b.spec.name, {wallOf(b)}, b.spec.temperature);
  for (size_t k = 0, first = first_sphere + spheres_.size(); k < meshes_.count();
       first += meshes_.mesh(k).vertices.size(), ++k) {
    const MeshSpec &m = meshes_.mesh(k);
    if (!m.body || !m.spec.heated() || named(m.name)) continue;
    std::vector<size_t> walls(m.vertices.size());
    std::iota(walls.begin(), walls.end(), first);
    holdWalls(m.name, walls, m.spec.temperature);
  }
  own_wall_heat_.assign(own_walls_.size(), 0.0);
  std::vector<HeatPatchSpec> patches;
  PetscCall(readHeatPatches(options, comm_, &patches));
  wall_set_ = {&planes_, box_faces_, &boxes_, &cylinders_, {box_.lo[0], box_.lo[1], box_.lo[2]},
               {box_.hi[0], box_.hi[1], box_.hi[2]}, dim_};
  PetscCall(wall_patches_.setUp(comm_, patches, std::vector<std::string>(names.begin(), names.begin() + (std::ptrdiff_t)patch_walls),
                                wall_set_, with_gas));
  wall_conduction_ = !wall_patches_.empty() || std::any_of(wall_temperature_.begin(), wall_temperature_.end(),
                                                           [](double t) { return !std::isnan(t); });
  if (wall_conduction_ || options.helpRequested())
    PetscCall(options.getReal("-dem_wall_conductivity", wall_conductivity_, "W/(m K)",
                              "thermal conductivity of the walls (16: stainless steel)", &wall_conductivity_,
                              Bound::leftOpen(0, 1e4)));
  PetscFunctionReturn(0);
}

void DemSolver::holdWalls(const std::string &name, const std::vector<size_t> &walls, double temperature) {
  for (size_t w : walls) wall_temperature_[w] = temperature, own_wall_of_[w] = (int)own_walls_.size();
  own_wall_names_.push_back(name);
  own_walls_.push_back(walls);
}

PetscErrorCode DemSolver::readRoughSpots(OptionRegistry &options) {
  PetscFunctionBeginUser;
  std::string spot;
  PetscCall(options.getChoice("-dem_conduction_spot", "smooth", {"smooth", "rough"},
                              "the contact spot's surfaces: smooth (Batchelor-O'Brien alone) or rough (in series "
                              "with the micro-contacts of Cooper, Mikic & Yovanovich; contact/conduction.h)",
                              &spot));
  if (spot == "smooth" && !options.helpRequested()) PetscFunctionReturn(0);
  const size_t species = materials_.size();
  std::vector<PetscReal> roughness, slope, hardness;
  PetscCall(options.getRealArray("-dem_surface_roughness", {1e-6}, "m",
                                 "RMS surface roughness sigma of the particles, one per species (of the original "
                                 "particles when coarse-grained)",
                                 1, 16, &roughness, Bound::leftOpen(0, 0.01)));
  PetscCall(options.getRealArray("-dem_asperity_slope", {}, "",
                                 "mean absolute asperity slope m of the particles' surfaces, one per species "
                                 "(default: m = 0.125 (sigma/1 um)^0.402, Antonetti's correlation for bead-blasted "
                                 "metals, sigma 0.2-10 um)",
                                 0, 16, &slope, Bound::leftOpen(0, 10)));
  PetscCall(options.getRealArray("-dem_microhardness", {5.5e9}, "Pa",
                                 "microhardness H_c of the particles' surfaces, one per species (5.5e9: soda-lime "
                                 "glass)",
                                 1, 16, &hardness, Bound::modulus()));
  for (auto [name, list] : {std::pair{"-dem_surface_roughness", &roughness}, std::pair{"-dem_microhardness", &hardness},
                            std::pair{"-dem_asperity_slope", &slope}})
    PetscCheck(list->empty() || list->size() == 1 || list->size() == species, comm_, PETSC_ERR_USER_INPUT,
               "%s has %d values but %d species are defined: give one value per species, or one for all", name,
               (int)list->size(), (int)species);
  std::vector<SurfaceTexture> surfaces(species);
  for (size_t s = 0; s < species; ++s) {
    SurfaceTexture &t = surfaces[s];
    const double sigma = roughness[roughness.size() == 1 ? 0 : s];
    t.slope = slope.empty() ? 0.125 * std::pow(sigma / 1e-6, 0.402) : slope[slope.size() == 1 ? 0 : s];
    t.roughness = sigma * materials_[s].coarse_grain; // similarity: the surface's lengths go as l
    t.hardness = hardness[hardness.size() == 1 ? 0 : s];
  }
  if (spot == "smooth") PetscFunctionReturn(0);
  texture_pp_.clear();
  for (const SurfaceTexture &a : surfaces) {
    for (const SurfaceTexture &b : surfaces)
      texture_pp_.push_back({std::hypot(a.roughness, b.roughness), std::hypot(a.slope, b.slope),
                             std::min(a.hardness, b.hardness)});
    texture_pw_.push_back(a); // a smooth wall, not softer than the particle
  }
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::readGasConduction(OptionRegistry &options, const DemEmbedding &embedding) {
  PetscFunctionBeginUser;
  std::string model;
  PetscCall(options.getChoice("-dem_gas_conduction", "none", {"none", "cheng"},
                              "conduction through the stagnant gas between touching and near particles and walls "
                              "(cheng: model B of Cheng, Yu & Zulli 1999, radial paths from isothermal cores through "
                              "the Voronoi double cone; contact/gas_gap.h)",
                              &model));
  if (model == "none" && !options.helpRequested()) PetscFunctionReturn(0);
  GasLens lens;
  if (embedding.gas_conductivity > 0) {
    gas_conductivity_ = embedding.gas_conductivity; // the scene's gas: -fluid_conductivity
  } else {
    gas_conductivity_ = 0.0257;
    PetscCall(options.getReal("-dem_gas_conductivity", gas_conductivity_, "W/(m K)",
                              "thermal conductivity k_g of the stagnant gas between the particles, in a scene "
                              "without a gas phase (0.0257: air at 20 C; a coupled scene uses -fluid_conductivity)",
                              &gas_conductivity_, Bound::leftOpen(0, 10)));
  }
  PetscCall(options.getReal("-dem_gas_jump_distance", lens.jump, "m",
                            "temperature-jump distance g of the gas at each surface (Smoluchowski): a gap conducts "
                            "as if 2g wider; g = (2-a)/a 2gamma/(gamma+1) Lambda/Pr (Kennard 1938), 1.3e-7 for air "
                            "at 20 C and 1 atm (mean free path Lambda 0.065 um, accommodation a 0.9), growing as "
                            "1/pressure (of the original particles when coarse-grained)",
                            &lens.jump, Bound::lengthOrZero()));
  PetscCall(options.getReal("-dem_gas_min_gap", lens.min_gap, "m",
                            "smallest gas gap: surface roughness keeps the surfaces at least this far apart, about "
                            "3 times the combined RMS roughness (0: smooth; of the original particles when "
                            "coarse-grained)",
                            &lens.min_gap, Bound::lengthOrZero()));
  PetscCall(options.getReal("-dem_gas_cutoff", lens.cutoff, "",
                            "largest surface gap the gas conducts across, in units of the pair's R_e = 2R* (R for "
                            "equal spheres; a particle's radius against a wall); the Voronoi face of the model "
                            "vanishes at 1.2",
                            &lens.cutoff, Bound::leftOpen(0, 1.2)));
  PetscCall(options.getReal("-dem_gas_core_ratio", lens.core_ratio, "",
                            "radius of a particle's isothermal core / its radius (model B; 0.62 puts a dense random "
                            "bed closest to Zehner-Schluender's conductivity for k_s/k_g 10-1000, docs/physics.md 5.2)",
                            &lens.core_ratio, Bound{0.0, 1.0, true, true}));
  if (model == "none") PetscFunctionReturn(0);
  const bool one_grain = std::all_of(materials_.begin(), materials_.end(),
                                     [&](const Material &m) { return m.coarse_grain == coarse_grain_; });
  PetscCheck(one_grain, comm_, PETSC_ERR_USER_INPUT,
             "-dem_gas_conduction needs one -dem_coarse_grain for all species (its gap lengths go as l)");
  lens.jump *= coarse_grain_; // similarity: the gap's lengths go as l, so that H_l = l H_O
  lens.min_gap *= coarse_grain_;
  gas_lens_ = std::make_unique<GasLens>(lens);
  gas_range_ = lens.cutoff * r_max_; // R_e <= the larger radius of a pair, a particle's own against a wall
  PetscFunctionReturn(0);
}

template <class NormalLaw> void DemSolver::conductPairs(const NormalLaw &normal) {
  const PetscInt S = moduli_.species;
  const bool rough = !texture_pp_.empty();
  forEachPairContact(
      [&](PetscInt i, PetscInt j, int, const double *, double overlap) {
        const size_t s_i = (size_t)set_.species[i], s_j = (size_t)set_.species[j], s_ij = s_i * (size_t)S + s_j;
        const double r_i = set_.radius[i], r_j = set_.radius[j];
        const double k_i = materials_[s_i].conductivity, k_j = materials_[s_j].conductivity;
        ContactPair pair;
        pair.young = moduli_.young_pp[s_ij];
        pair.radius = r_i * r_j / (r_i + r_j);
        double h = 0, gap = -overlap, spot = 0;
        if (overlap > 0) {
          const double force = normal.force(pair, overlap);
          spot = conduction_->contactRadius(pair.radius, overlap, force, real_moduli_.young_pp[s_ij]);
          h = BatchelorOBrien::conductance(spot, k_i, k_j);
          if (rough) h = RoughSpot::conductance(h, spot, force, k_i, k_j, texture_pp_[s_ij]);
          gap = -spot * spot / pair.radius; // the real overlap (Hertz: a² = R* δ)
        }
        if (gas_lens_ && gas_lens_->reaches(GasLens::pairRadius(r_i, r_j), gap))
          h += gas_lens_->pair(r_i, r_j, k_i, k_j, gas_conductivity_, gap, spot);
        if (h == 0) return;
        if (conductance_sink_) conductance_sink_->pair(i, j, h);
        const double q = h * (ghosted_temperature_[(size_t)j] - ghosted_temperature_[(size_t)i]);
        heat_rate_[(size_t)i] += q;
        heat_rate_[(size_t)j] -= q;
        conductance_sum_[(size_t)i] += h;
        conductance_sum_[(size_t)j] += h;
      },
      [](auto...) {}, gas_range_);
}

template <class NormalLaw, class Shape>
void DemSolver::conductWalls(const NormalLaw &normal, const std::vector<Shape> &walls,
                             const std::vector<WallCandidate> &candidates, size_t first_wall, double dt) {
  const bool rough = !texture_pw_.empty();
  // A wall at a fixed temperature is a reservoir: its heat is counted (thermalDiagnostics).
  forEachWallContact(
      walls, candidates,
      [&](size_t c, PetscInt p, const double *n, double overlap) {
        const size_t w = first_wall + (size_t)candidates[c].wall;
        const size_t s = (size_t)set_.species[p];
        const double r = set_.radius[p], k_p = materials_[s].conductivity;
        // A patch of the wall under the particle's centre (wall_heat.h) overrides the wall's temperature.
        const double *x = &set_.position[3 * (size_t)p];
        const double foot[3] = {x[0] - (r - overlap) * n[0], x[1] - (r - overlap) * n[1], x[2] - (r - overlap) * n[2]};
        const int patch = wall_patches_.patchAt(w, foot);
        const bool flux = patch >= 0 && wall_patches_.isFlux(patch);
        const double t_wall = patch >= 0 ? wall_patches_.temperature(patch) : wall_temperature_[w];
        if (std::isnan(t_wall) && !flux) return;
        ContactPair pair;
        pair.young = moduli_.young_pw[s];
        pair.radius = r;
        double h = 0, gap = -overlap, spot = 0;
        if (overlap > 0) {
          const double force = normal.force(pair, overlap);
          spot = conduction_->contactRadius(r, overlap, force, real_moduli_.young_pw[s]);
          h = BatchelorOBrien::conductance(spot, k_p, wall_conductivity_);
          if (rough) h = RoughSpot::conductance(h, spot, force, k_p, wall_conductivity_, texture_pw_[s]);
          gap = -spot * spot / r;
        }
        if (gas_lens_ && gas_lens_->reaches(r, gap)) h += gas_lens_->wall(r, k_p, gas_conductivity_, gap, spot);
        if (h == 0) return;
        if (conductance_sink_) conductance_sink_->wall(p, w, h, t_wall);
        if (flux) { // its share of the patch's flux when all its contacts are known (applyFlux)
          wall_patches_.deferFlux(patch, p, h, ghosted_temperature_[(size_t)p]);
          return;
        }
        const double q = h * (t_wall - ghosted_temperature_[(size_t)p]);
        heat_rate_[(size_t)p] += q;
        conductance_sum_[(size_t)p] += h;
        wall_heat_ += q * dt;
        if (patch >= 0) wall_patches_.add(patch, q, dt);
        else if (own_wall_of_[w] >= 0)
          own_wall_heat_[(size_t)own_wall_of_[w]] += q * dt;
      },
      [](size_t) {}, gas_range_);
}

PetscErrorCode DemSolver::conductHeat(double dt) {
  PetscFunctionBeginUser;
  if (!conduction_) PetscFunctionReturn(0);
  const size_t total = (size_t)set_.total();
  ghosted_temperature_.resize(total);
  std::copy(temperatures().begin(), temperatures().end(), ghosted_temperature_.begin());
  PetscCall(halo_.updateGhostValues(set_, ghosted_temperature_.data()));
  heat_rate_.assign(total, 0.0);
  conductance_sum_.assign(total, 0.0);
  wall_patches_.beginStep(heat_time_);
  std::visit(
      [&](const auto &normal) {
        conductPairs(normal);
        if (!wall_conduction_) return;
        forEachWallKind([&](const auto &walls, const std::vector<WallCandidate> &candidates, CandidateHistory &,
                            size_t first, int) { conductWalls(normal, walls, candidates, first, dt); });
      },
      contact_->normal);
  PetscCall(wall_patches_.applyFlux(comm_, dt, ghosted_temperature_, &heat_rate_, &conductance_sum_, &wall_heat_));
  PetscCall(halo_.returnGhostValues(set_, heat_rate_.data()));
  PetscCall(halo_.returnGhostValues(set_, conductance_sum_.data()));
  std::vector<PetscReal> &temperature = temperatures();
  conduction_rate_ = 0;
  std::vector<PetscReal> &conductive = set_.scalars[(size_t)conductive_rate_field_];
  for (PetscInt p = 0; p < set_.local; ++p) {
    const double capacity = heatCapacity(p);
    conductive[(size_t)p] = heat_rate_[(size_t)p];
    temperature[(size_t)p] += dt * heat_rate_[(size_t)p] / capacity;
    conduction_rate_ = std::max(conduction_rate_, conductance_sum_[(size_t)p] / capacity);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::thermalDiagnostics(double *enthalpy, double *mean_temperature, double *wall_heat) {
  PetscFunctionBeginUser;
  PetscCheck(hasHeat(), comm_, PETSC_ERR_ORDER, "thermalDiagnostics: the particles carry no temperature (no -heat)");
  const std::vector<PetscReal> &temperature = temperatures();
  double sums[4] = {0, 0, 0, wall_heat_}, totals[4]; // Σ C T, Σ m T, Σ m, the walls' heat
  for (PetscInt p = 0; p < set_.local; ++p) {
    sums[0] += heatCapacity(p) * temperature[(size_t)p];
    sums[1] += set_.mass[p] * temperature[(size_t)p];
    sums[2] += set_.mass[p];
  }
  PetscCallMPI(MPI_Allreduce(sums, totals, 4, MPI_DOUBLE, MPI_SUM, comm_));
  *enthalpy = totals[0];
  *mean_temperature = totals[2] > 0 ? totals[1] / totals[2] : 0.0;
  *wall_heat = totals[3];
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::wallPatchValues(std::vector<double> *temperature, std::vector<double> *rate,
                                          std::vector<double> *heat) {
  return wall_patches_.totals(comm_, temperature, rate, heat);
}

PetscErrorCode DemSolver::ownWallHeats(std::vector<double> *heats) {
  PetscFunctionBeginUser;
  heats->assign(own_wall_heat_.size(), 0.0);
  if (!heats->empty())
    PetscCallMPI(MPI_Allreduce(own_wall_heat_.data(), heats->data(), (int)heats->size(), MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
