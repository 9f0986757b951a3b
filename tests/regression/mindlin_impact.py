"""Reference integrator of oblique Hertz impacts with a Mindlin tangential contact, written
independently of the code, for tests/regression/dem_chung_ooi*.py.

Scaled variables (Tsuji et al. 1992; Maw, Barber & Fawcett 1976): overlap delta = L x, time
t = T tau, with kappa = (4/3) E* sqrt(R*), L = (v_n sqrt(m*/kappa))^(4/5), T = L / v_n. Then
    x'' = -f_n,   f_n = max(x^1.5 + alpha x^0.25 x', 0)            (Hertz + Tsuji damping)
and the slip of the contact point w = v_c / v_n (solid spheres: the contact point's
tangential mass is (2/7) m*) follows
    w' = 3.5 g,   |g| <= mu f_n,
g the tangential force in units of kappa L^1.5. Mindlin's stiffness k_t = 8 G* sqrt(R* delta)
is c sqrt(x) in these units, c = (6/7) chi, chi = (7/2)(2 G*/E*). The three tangential
forms of the code (src/dem/contact/):
  total     F = -k_t xi:        xi' = w, g = -c sqrt(x) xi; sliding: xi = -g / (c sqrt(x));
  mindlin   incremental:        g <- g sqrt(x/x_old) while x shrinks, g' = -c sqrt(x) w;
  mdr       Mindlin-Deresiewicz by dimensionality reduction (Popov & Hess 2015): springs
            u(rho) on 0 <= rho < sqrt(x), each entering at 0, u' = w, |c u| <= mu 1.5 (x - rho^2)
            f_n / x^1.5 (its own Coulomb limit), dropped on leaving; g = -c sum u d(rho).
            With `springs` large this is the exact Mindlin-Deresiewicz contact.
Steps: the normal motion by RK4, the tangential state once per step after it (first order;
`steps` sets the resolution; callers check convergence by doubling it)."""
import numpy as np


def chi_of(young, shear):
    """chi = (7/2) (2 G*/E*) of a pair with contact moduli E* and G* (contact_pair.h)."""
    return 3.5 * 2.0 * shear / young


def impacts(slip, chi, mu, alpha=0.0, model="total", steps=8000, springs=150):
    """Impacts of incoming contact-point slips `slip` (array of v_c/v_n). Returns the outgoing
    slips w' (array) and the tangential impulses in units of m* v_n (J_t / (m* v_n), the sign
    of -slip when the friction opposes it) and the normal restitution -x'(end)."""
    w = np.array(slip, dtype=float)
    n = w.size
    h = 4.0 / steps
    c = 6.0 / 7.0 * chi
    x, u = np.zeros(n), np.ones(n)
    xi, g = np.zeros(n), np.zeros(n)
    rho_max = 1.2 * 1.25 ** 0.2  # above sqrt(x_max) = (5/4)^(1/5) of an elastic impact
    drho = rho_max / springs
    rho = (np.arange(springs) + 0.5) * drho
    U = np.zeros((n, springs)) if model == "mdr" else None
    impulse = np.zeros(n)
    done = np.zeros(n, bool)
    w_out, j_out, e_out = np.zeros(n), np.zeros(n), np.zeros(n)

    def normal_force(x, u):
        xp = np.maximum(x, 0.0)
        return np.where(x > 0, np.maximum(xp ** 1.5 + alpha * xp ** 0.25 * u, 0.0), 0.0)

    for _ in range(10 * steps):
        # RK4 for (x, u).
        k1x, k1u = u, -normal_force(x, u)
        k2x, k2u = u + 0.5 * h * k1u, -normal_force(x + 0.5 * h * k1x, u + 0.5 * h * k1u)
        k3x, k3u = u + 0.5 * h * k2u, -normal_force(x + 0.5 * h * k2x, u + 0.5 * h * k2u)
        k4x, k4u = u + h * k3u, -normal_force(x + h * k3x, u + h * k3u)
        x_new = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        u_new = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u)
        xp = np.maximum(x_new, 0.0)
        root = np.sqrt(xp)
        fn = normal_force(x_new, u_new)
        limit = mu * fn
        if model == "total":
            xi = np.where(xp > 0, xi + w * h, 0.0)
            g = -c * root * xi
            over = np.abs(g) > limit
            g = np.where(over, np.sign(g) * limit, g)
            xi = np.where(over & (root > 0), -g / (c * np.where(root > 0, root, 1.0)), xi)
        elif model == "mindlin":
            shrink = np.where((x_new < x) & (x > 0), root / np.sqrt(np.where(x > 0, x, 1.0)), 1.0)
            g = np.where(xp > 0, g * shrink - c * root * w * h, 0.0)
            g = np.clip(g, -limit, limit)
        elif model == "mdr":
            gap = xp[:, None] - rho[None, :] ** 2
            inside = gap > 0
            U = np.where(inside, U + w[:, None] * h, 0.0)
            ratio = np.where(xp > 0, fn / np.where(xp > 0, xp ** 1.5, 1.0), 0.0)
            cap = mu * 1.5 * np.maximum(gap, 0.0) * ratio[:, None] / c
            U = np.clip(U, -cap, cap)
            g = -c * U.sum(axis=1) * drho
            g = np.clip(g, -limit, limit)
        else:
            raise ValueError("unknown tangential model " + model)
        w = w + 3.5 * g * h
        impulse = impulse + g * h
        ended = ~done & (x_new < 0) & (u_new < 0)
        w_out[ended], j_out[ended], e_out[ended] = w[ended], impulse[ended], -u_new[ended]
        done |= ended
        x, u = x_new, u_new
        if done.all():
            return w_out, j_out, e_out
    raise RuntimeError("mindlin_impact: a contact did not end")
