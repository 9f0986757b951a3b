"""An OpenFOAM (v1912, Debian's `openfoam`) DPMFoam case of the jet bed, written from the same
numbers as the Tsunagi run it is timed against (run.py passes them in).

The bed is quasi-2D as in Tsunagi: one layer of cells `depth` deep with empty front and back
patches, so that DPMFoam solves a 2D gas and keeps its particles in the mid-plane (its log
says "Solving 2-D cloud"). The bottom is split into a wall, the jet patch (one cell wide
when the jet covers one cell) and a wall; the top is a pressure outlet.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "validation", "reference"))
from closed_forms import tsuji_alpha  # noqa: E402  (validation/reference/closed_forms.py)

HEADER = """FoamFile
{
    version     2.0;
    format      ascii;
    class       %s;
    object      %s;
}
"""


def _write(path, cls, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER % (cls, os.path.basename(path)) + text)


def _x_breaks(c):
    """The blocks' edges across x: wall | jet | wall, or one block for a uniform inlet."""
    if c.get("inlet_velocity") is not None:
        return [0.0, c["width"]], [c["nx"]]
    x = [0.0, c["jet_centre"] - c["jet_width"] / 2, c["jet_centre"] + c["jet_width"] / 2, c["width"]]
    dx = c["width"] / c["nx"]
    cells = [round((x[i + 1] - x[i]) / dx) for i in range(3)]
    if sum(cells) != c["nx"] or any(abs(cells[i] * dx - (x[i + 1] - x[i])) > 1e-9 for i in range(3)):
        raise SystemExit("the jet's edges must lie on cell faces of the %d-cell grid" % c["nx"])
    return x, cells


def _block_mesh(c):
    """Blocks across x (_x_breaks); one cell deep with empty front and back (2D) or nz cells
    between walls (3D). Returns the blockMeshDict and {patch name: OpenFOAM type}."""
    x, cells = _x_breaks(c)
    nb, H, D = len(cells), c["height"], c["depth"]
    nz = c.get("nz", 0)
    row = len(x)
    vertices = ["(%.9g %.9g %.9g)" % (xi, y, z) for z in (0.0, D) for y in (0.0, H) for xi in x]

    def v(i, j, k):
        return k * 2 * row + j * row + i
    faces = {"bottom": [], "jet": [], "inlet": [], "top": [], "walls": [], "frontAndBack": []}
    blocks = []
    for b in range(nb):
        blocks.append("hex (%d %d %d %d %d %d %d %d) (%d %d %d) simpleGrading (1 1 1)" % (
            v(b, 0, 0), v(b + 1, 0, 0), v(b + 1, 1, 0), v(b, 1, 0),
            v(b, 0, 1), v(b + 1, 0, 1), v(b + 1, 1, 1), v(b, 1, 1), cells[b], c["ny"], max(nz, 1)))
        bottom = "(%d %d %d %d)" % (v(b, 0, 0), v(b, 0, 1), v(b + 1, 0, 1), v(b + 1, 0, 0))
        faces["inlet" if nb == 1 else "jet" if b == 1 else "bottom"].append(bottom)
        faces["top"].append("(%d %d %d %d)" % (v(b, 1, 0), v(b + 1, 1, 0), v(b + 1, 1, 1), v(b, 1, 1)))
        sides = "walls" if nz else "frontAndBack"
        faces[sides].append("(%d %d %d %d)" % (v(b, 0, 0), v(b, 1, 0), v(b + 1, 1, 0), v(b + 1, 0, 0)))
        faces[sides].append("(%d %d %d %d)" % (v(b, 0, 1), v(b + 1, 0, 1), v(b + 1, 1, 1), v(b, 1, 1)))
    faces["walls"].append("(%d %d %d %d)" % (v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0)))
    faces["walls"].append("(%d %d %d %d)" % (v(nb, 0, 0), v(nb, 1, 0), v(nb, 1, 1), v(nb, 0, 1)))
    kinds = {"bottom": "wall", "jet": "patch", "inlet": "patch", "top": "patch", "walls": "wall",
             "frontAndBack": "empty"}
    patches = {name: kinds[name] for name in faces if faces[name]}
    boundary = "".join("    %s\n    {\n        type %s;\n        faces\n        (\n%s\n        );\n    }\n" % (
        name, kind, "\n".join("            " + f for f in faces[name])) for name, kind in patches.items())
    text = ("scale 1;\n\nvertices\n(\n%s\n);\n\nblocks\n(\n%s\n);\n\nedges\n(\n);\n\nboundary\n(\n%s);\n"
            % ("\n".join("    " + s for s in vertices), "\n".join("    " + s for s in blocks), boundary))
    return text, patches


def _fields(c, patches):
    """U.air and p: no-slip walls, the jet's fixed gas velocity or a uniform superficial inlet
    (interstitialInletVelocity: U = U_s / eps at the face), a pressure outlet at the top."""
    velocity = {
        "walls": "type noSlip;", "bottom": "type noSlip;",
        "jet": "type fixedValue; value uniform (0 %.9g 0);" % c.get("jet_velocity", 0.0),
        "inlet": "type interstitialInletVelocity; inletVelocity uniform (0 %.9g 0); value uniform (0 0 0); "
                 "phi phi.air; alpha alpha.air;" % (c.get("inlet_velocity") or 0.0),
        "top": "type pressureInletOutletVelocity; phi phi.air; inletValue uniform (0 0 0); value uniform (0 0 0);",
        "frontAndBack": "type empty;"}
    pressure = {name: "type fixedFluxPressure; value uniform 0;" for name in ("walls", "bottom", "jet", "inlet")}
    pressure.update(top="type fixedValue; value uniform 0;", frontAndBack="type empty;")

    def field(dimensions, internal, entries):
        return "dimensions %s;\ninternalField uniform %s;\nboundaryField\n{\n%s}\n" % (
            dimensions, internal, "".join("    %s { %s }\n" % (name, entries[name]) for name in patches))
    return (field("[0 1 -1 0 0 0 0]", "(0 0 0)", velocity), field("[0 2 -2 0 0 0 0]", "0", pressure))


def _cloud(c):
    """The particles, their forces and contacts. The walls are given a modulus 1e6 times the
    particles' so that E* = 1 / ((1 - nu^2)/E + (1 - nu_w^2)/E_w) is that of a rigid wall,
    E / (1 - nu^2), as in Tsunagi (-dem_wall_young 0)."""
    # DPMFoam's force is not clipped at zero: its alpha for the same restitution differs.
    alpha = tsuji_alpha(c["restitution"], clipped=False)
    walls = "\n".join("            %s { type rebound; e 1; mu 0; }" % name
                      for name in c["patches"] if name != "frontAndBack")
    return """solution
{
    active          true;
    coupled         true;
    transient       yes;
    cellValueSourceCorrection off;
    interpolationSchemes
    {
        rho.air         cell;
        U.air           cellPoint;
        mu.air          cell;
    }
    integrationSchemes { U Euler; }
    sourceTerms { schemes { U semiImplicit 1; } }
}

constantProperties
{
    parcelTypeId    1;
    rhoMin          1e-15;
    minParcelMass   1e-15;
    rho0            %(rho_p).9g;
    youngsModulus   %(young).9g;
    poissonsRatio   %(poisson).9g;
    constantVolume  false;
    alphaMax        %(alpha_max).9g;
}

subModels
{
    particleForces
    {
        ErgunWenYuDrag { alphac alpha.air; }
        gravity;
    }
    injectionModels
    {
        bed
        {
            type            manualInjection;
            massTotal       0;
            parcelBasisType fixed;
            nParticle       1;
            SOI             0;
            positionsFile   "kinematicCloudPositions";
            U0              (0 0 0);
            sizeDistribution { type fixedValue; fixedValueDistribution { value %(diameter).9g; } }
        }
    }
    dispersionModel none;
    patchInteractionModel localInteraction;
    localInteractionCoeffs
    {
        patches
        (
%(walls)s
        );
    }
    heatTransferModel none;
    surfaceFilmModel none;
    collisionModel pairCollision;
    pairCollisionCoeffs
    {
        maxInteractionDistance %(diameter).9g;
        writeReferredParticleCloud no;
        pairModel pairSpringSliderDashpot;
        pairSpringSliderDashpotCoeffs
        {
            useEquivalentSize   no;
            alpha               %(alpha).9g;
            b                   1.5;
            mu                  %(friction).9g;
            cohesionEnergyDensity 0;
            collisionResolutionSteps %(resolution_steps).6g;
        }
        wallModel wallSpringSliderDashpot;
        wallSpringSliderDashpotCoeffs
        {
            useEquivalentSize   no;
            collisionResolutionSteps %(resolution_steps).6g;
            youngsModulus       %(wall_young).9g;
            poissonsRatio       %(poisson).9g;
            alpha               %(alpha).9g;
            b                   1.5;
            mu                  %(friction).9g;
            cohesionEnergyDensity 0;
        }
        U U.air;
    }
    stochasticCollisionModel none;
    radiation off;
}

cloudFunctions {}
""" % dict(c, alpha=alpha, alpha_max=1.0 - c["void_fraction_min"], walls=walls,
         wall_young=1e6 * c["young"])


def _control(c):
    probes = []
    for y in c["probe_heights"]:
        nz = max(c.get("nz", 0), 1)
        for k in range(nz):
            for i in range(c["nx"]):
                probes.append("(%.9g %.9g %.9g)" % ((i + 0.5) * c["width"] / c["nx"], y,
                                                    (k + 0.5) * c["depth"] / nz))
    return """application     DPMFoam;
startFrom       startTime;
startTime       0;
stopAt          endTime;
endTime         %(end_time).9g;
deltaT          %(dt).9g;
writeControl    runTime;
writeInterval   %(end_time).9g;
purgeWrite      0;
writeFormat     ascii;
writePrecision  8;
writeCompression off;
timeFormat      general;
timePrecision   8;
runTimeModifiable no;

functions
{
    pressure
    {
        type            probes;
        libs            ("libsampling.so");
        writeControl    timeStep;
        writeInterval   %(probe_every)d;
        fields          (p);
        probeLocations
        (
%(probes)s
        );
    }
}
""" % dict(c, probes="\n".join("            " + p for p in probes))


SCHEMES = """ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    default         none;
    div(alphaPhi.air,U.air)    Gauss linearUpwindV unlimited;
    div(((alpha.air*nuEff.air)*dev2(T(grad(U.air))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
"""

SOLUTION = """solvers
{
    p      { solver GAMG; tolerance 1e-06; relTol 0.01; smoother GaussSeidel; }
    pFinal { solver GAMG; tolerance 1e-06; relTol 0;    smoother GaussSeidel; }
    "U.air.*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-05; relTol 0; }
}
PIMPLE
{
    nOuterCorrectors 1;
    nCorrectors     2;
    momentumPredictor yes;
    nNonOrthogonalCorrectors 0;
    pRefCell        0;
    pRefValue       0;
}
"""


def write_case(folder, c, positions):
    """The case in `folder` (made); `c` the numbers (see run.py), `positions` (N, 3) in m."""
    mesh, patches = _block_mesh(c)
    c = dict(c, patches=patches)
    u, p = _fields(c, patches)
    _write(os.path.join(folder, "0", "U.air"), "volVectorField", u)
    _write(os.path.join(folder, "0", "p"), "volScalarField", p)
    _write(os.path.join(folder, "constant", "g"), "uniformDimensionedVectorField",
           "dimensions [0 1 -2 0 0 0 0];\nvalue (0 %.9g 0);\n" % c["gravity"])
    _write(os.path.join(folder, "constant", "transportProperties"), "dictionary",
           "continuousPhase air;\nrho.air %.9g;\ntransportModel Newtonian;\nnu %.9g;\n"
           % (c["rho_g"], c["mu_g"] / c["rho_g"]))
    _write(os.path.join(folder, "constant", "turbulenceProperties.air"), "dictionary",
           "simulationType laminar;\n")
    _write(os.path.join(folder, "constant", "kinematicCloudProperties"), "dictionary", _cloud(c))
    _write(os.path.join(folder, "constant", "kinematicCloudPositions"), "vectorField",
           "(\n%s\n)\n" % "\n".join("(%.9g %.9g %.9g)" % (x, y, z if c.get("nz") else c["depth"] / 2)
                                  for x, y, z in positions))
    _write(os.path.join(folder, "system", "blockMeshDict"), "dictionary", mesh)
    _write(os.path.join(folder, "system", "controlDict"), "dictionary", _control(c))
    _write(os.path.join(folder, "system", "fvSchemes"), "dictionary", SCHEMES)
    _write(os.path.join(folder, "system", "fvSolution"), "dictionary", SOLUTION)

