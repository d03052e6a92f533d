"""Soft-particle contact law (Brennen, *Fundamentals of Multiphase Flow*, CUP 2005, ch. 13 §13.2; Cundall & Strack
1979; docs/reference.md §11).

Normal: a spring K and a dashpot C in parallel, F_n = K δ − C v_n (δ overlap, v_n = d(separation)/dt, so the
dashpot resists approach and separation). F_n is not clipped: just before the particles part it is slightly
tensile, as in the damped oscillator behind eqs. 13.1-13.2 (and LAMMPS gran/hooke), so that ε and t_c hold. With two equal particles of mass m_p the relative motion is a damped
oscillator of reduced mass m_p/2 and (Brennen §13.2)

    ε   = exp(−π C / [2 m_p K − C²]^½)        (13.1)
    t_c = π m_p / [2 m_p K − C²]^½            (13.2)

For unequal particles the same oscillator has reduced mass m* = m_i m_j/(m_i + m_j) (m* = m_p/2 gives 13.1-13.2).
`hopper` keeps ε the same for every pair by fixing the damping *ratio* ζ = C / (2 √(m* K)); solving 13.1 for C with
m_p = 2 m* gives [D]

    ζ = −ln ε / √(π² + ln² ε),      C = 2 ζ √(m* K).

A pair may instead be given a damping *rate* γ_n (units 1/time) with C = m* γ_n: this is LAMMPS `gran/hooke`
(damping on the reduced mass), used for the benchmark scene.

Tangential: a spring K_t on the accumulated tangential displacement s (history, Cundall–Strack), an optional
dashpot C_t, and Coulomb's limit |F_t| ≤ μ* F_n (with F_n clipped at zero: a contact in tension carries no
friction). s is projected onto the tangent plane every step, and when the limit is reached it is reset to the value
that gives |F_t| = μ* F_n exactly (both as LAMMPS `gran/hooke/history`). s is deleted when the contact opens.

Rolling resistance (LAMMPS `pair_style granular ... rolling sds`, src/GRANULAR/gran_sub_mod_rolling.cpp and
granular_model.cpp, read at lammps/lammps 6cdae563 and 14dc2fb1; an elastic-plastic spring-dashpot-slider, model
type C of Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206: 269): a spring K_r and a dashpot C_r on the rolling
displacement ξ_r, integrated from the rolling velocity v_rl = R* (ω_i − ω_j) × n (Wang et al. 2015, Particuology 23:
49, eq. 31), F_r = −K_r ξ_r − C_r v_rl, capped at |F_r| ≤ μ_r F_n (ξ_r reset to the value that gives the cap, as for
the tangential spring); the torque R* n × F_r acts on i and its opposite on j (no force). ξ_r follows the turning
contact normal as the tangential displacement does: projected onto the tangent plane, or with tangential_history
"rotated" projected and rescaled to its length (as LAMMPS does). μ_r = 0 switches it off. K_r = rolling_stiffness_ratio
× K and C_r = rolling_damping_ratio × C.

Hertz option: every contact force (the springs and the dashpots, rolling included) is multiplied by √(δ R*),
R* = R_i R_j/(R_i + R_j) (LAMMPS `gran/hertz/history` convention), so K then has units of force/length².

Units: SI in scenes (N/m for K in 3D, N/m per metre of depth for discs in 2D), or any consistent reduced set.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba as nb

from hopper.errors import InvalidInput
from hopper.validation import finite, positive

#: slots of one packed contact law (float64 array) used by the kernels: normal and tangential springs, dashpots
#: C = A·m* + B·√m*, Coulomb μ, Hertz flag, rolling spring, dashpot and μ_r, the dashpot-onset flag (1: weighted,
#: 0: plain) and the friction-limit flag (0: μ max(F_n, 0), 1: μ |F_n|)
KN, KT, AN, BN, AT, BT, MU, HERTZ, KR, AR, BR, MUR, ONSET, FABS, ARM, ROTATE = range(16)
LAW_SIZE = 16
#: ContactLaw.friction_limit: the normal force the Coulomb (and rolling) limits are taken of
FRICTION_LIMITS = ("compressive", "absolute")
#: ContactLaw.dashpot_onset: how the linear dashpot acts on the first and last step of a contact
DASHPOT_ONSETS = ("weighted", "plain")
#: ContactLaw.torque_arm: the lever of the tangential force on a particle of a pair
TORQUE_ARMS = ("radius", "contact_point")
#: ContactLaw.tangential_history: how the tangential displacement follows a turning contact normal
TANGENTIAL_HISTORIES = ("projected", "rotated")
#: LAMMPS's conventions, where they differ from hopper's defaults (docs/reference.md §10.4)
LAMMPS_CONVENTIONS = {"friction_limit": "absolute", "dashpot_onset": "plain", "torque_arm": "contact_point",
                      "tangential_history": "rotated"}
#: a history is rotated into the tangent plane only when its normal part matters (LAMMPS granular: EPSILON)
FRAME_EPS = 1.0e-10


def damping_ratio(restitution: float) -> float:
    """ζ = −ln ε / √(π² + ln² ε): the damping ratio that gives restitution ε by eq. 13.1 (derived above)."""
    if restitution >= 1.0:
        return 0.0
    ln_e = math.log(restitution)
    return -ln_e / math.sqrt(math.pi**2 + ln_e**2)


def restitution_eq13_1(m_p: float, K: float, C: float) -> float:
    """ε = exp(−π C / [2 m_p K − C²]^½), eq. 13.1, for two equal particles of mass m_p."""
    return math.exp(-math.pi * C / math.sqrt(2.0 * m_p * K - C * C))


def collision_time_eq13_2(m_p: float, K: float, C: float) -> float:
    """t_c = π m_p / [2 m_p K − C²]^½, eq. 13.2, for two equal particles of mass m_p (s)."""
    return math.pi * m_p / math.sqrt(2.0 * m_p * K - C * C)


@dataclass(frozen=True)
class ContactLaw:
    """One contact law (particle–particle or particle–wall).

    stiffness: K, N/m (linear) or N/m² (Hertz). tangential_stiffness_ratio: K_t/K.
    restitution: ε in (0, 1] (eq. 13.1), or damping_rate γ_n (1/s, C = m* γ_n, LAMMPS convention) if given.
    tangential_damping_ratio: C_t/C (LAMMPS gran/hooke default γ_t = γ_n/2, hence 0.5).
    friction: Coulomb μ* ≥ 0. hertz: Hertzian normal spring instead of the linear one.
    rolling_friction: μ_r ≥ 0 (dimensionless): the rolling torque is capped at μ_r R* F_n; 0 switches rolling
    resistance off. rolling_stiffness_ratio: K_r/K. Default 2/7, the default K_t/K: K_r R*² is then Iwashita &
    Oda's rolling stiffness k_r = k_s R*² (1998; eq. 7a of Ai et al. 2011, read in a reading card, [C]).
    rolling_damping_ratio: C_r/C. Default 0.5, a choice (LAMMPS has no default): the tangential default carried
    over, which damps the rocking of a sphere on a wall at about the normal damping ratio [D: ζ_r/ζ_n =
    0.5 √(K/(K_r (1 + α))) = 0.79 for spheres].
    friction_limit: "compressive" (default): |F_t| ≤ μ max(F_n, 0), a contact in tension (the dashpot's pull just
    before the particles part) carries no friction; "absolute": μ |F_n|, as LAMMPS (gran/hooke/history and the
    granular models' Fncrit = |F_n,tot|). The same for the rolling cap.
    dashpot_onset: "weighted" (default): the linear dashpot weighted on the first and last step of a contact by
    the part of the step the contact lasted (pair_force); "plain": unweighted, as LAMMPS.
    torque_arm (particle pairs): "radius" (default, as LAMMPS gran/hooke/history): the tangential force turns
    particle i with the lever R_i; "contact_point": R_i − δ/2, the middle of the overlap, as LAMMPS `pair_style
    granular`. Walls always take R (as both LAMMPS wall models).
    tangential_history: "projected" (default, as LAMMPS gran/hooke/history): the displacement projected onto the
    new tangent plane every step; "rotated": projected and scaled back to its old length, as LAMMPS's granular
    `linear_history` (Luding 2008 eq. 17) and `rolling sds`. The rolling displacement follows the same rule.
    """

    stiffness: float
    friction: float
    restitution: float = 1.0
    damping_rate: float | None = None
    tangential_stiffness_ratio: float = 2.0 / 7.0
    tangential_damping_ratio: float = 0.5
    hertz: bool = False
    rolling_friction: float = 0.0
    rolling_stiffness_ratio: float = 2.0 / 7.0
    rolling_damping_ratio: float = 0.5
    friction_limit: str = "compressive"
    dashpot_onset: str = "weighted"
    torque_arm: str = "radius"
    tangential_history: str = "projected"

    def __post_init__(self) -> None:
        positive("stiffness", self.stiffness)
        if finite("friction", self.friction) < 0:
            raise InvalidInput(f"friction must not be negative, got {self.friction:g}")
        e = finite("restitution", self.restitution)
        if not 0.0 < e <= 1.0:
            raise InvalidInput(f"restitution must be in (0, 1], got {e:g}")
        if self.damping_rate is not None and finite("damping_rate", self.damping_rate) < 0:
            raise InvalidInput(f"damping_rate must not be negative, got {self.damping_rate:g}")
        if finite("tangential_stiffness_ratio", self.tangential_stiffness_ratio) < 0:
            raise InvalidInput("tangential_stiffness_ratio must not be negative")
        for key in ("tangential_damping_ratio", "rolling_friction", "rolling_stiffness_ratio",
                    "rolling_damping_ratio"):
            if finite(key, getattr(self, key)) < 0:
                raise InvalidInput(f"{key} must not be negative, got {getattr(self, key):g}")
        for key, allowed in (("friction_limit", FRICTION_LIMITS), ("dashpot_onset", DASHPOT_ONSETS),
                             ("torque_arm", TORQUE_ARMS), ("tangential_history", TANGENTIAL_HISTORIES)):
            if getattr(self, key) not in allowed:
                raise InvalidInput(f"{key} must be one of {', '.join(allowed)}, got {getattr(self, key)!r}")

    def dashpot(self, m_eff: float) -> float:
        """Normal dashpot constant C for a pair of reduced mass m_eff (kg): m* γ_n, or 2 ζ √(m* K)."""
        if self.damping_rate is not None:
            return m_eff * self.damping_rate
        return 2.0 * damping_ratio(self.restitution) * math.sqrt(m_eff * self.stiffness)

    def packed(self) -> list[float]:
        """The law as the kernels read it (slots KN ... MUR): C = AN·m* + BN·√m*, C_t = AT·m* + BT·√m*,
        C_r = AR·m* + BR·√m*."""
        if self.damping_rate is not None:
            an, bn = self.damping_rate, 0.0
        else:
            an, bn = 0.0, 2.0 * damping_ratio(self.restitution) * math.sqrt(self.stiffness)
        r = self.tangential_damping_ratio
        q = self.rolling_damping_ratio
        return [self.stiffness, self.tangential_stiffness_ratio * self.stiffness, an, bn, r * an, r * bn,
                self.friction, 1.0 if self.hertz else 0.0, self.rolling_stiffness_ratio * self.stiffness, q * an,
                q * bn, self.rolling_friction, 1.0 if self.dashpot_onset == "weighted" else 0.0,
                1.0 if self.friction_limit == "absolute" else 0.0, 1.0 if self.torque_arm == "contact_point" else 0.0,
                1.0 if self.tangential_history == "rotated" else 0.0]

    def to_dict(self) -> dict:
        return {"stiffness": self.stiffness, "friction": self.friction, "restitution": self.restitution,
                "damping_rate": self.damping_rate, "damping_rate_reason": "" if self.damping_rate is not None else
                "not given: the dashpot follows from the restitution (eq. 13.1)",
                "tangential_stiffness_ratio": self.tangential_stiffness_ratio,
                "tangential_damping_ratio": self.tangential_damping_ratio, "hertz": self.hertz,
                "rolling_friction": self.rolling_friction, "rolling_stiffness_ratio": self.rolling_stiffness_ratio,
                "rolling_damping_ratio": self.rolling_damping_ratio, "friction_limit": self.friction_limit,
                "dashpot_onset": self.dashpot_onset, "torque_arm": self.torque_arm,
                "tangential_history": self.tangential_history}


def angular_frequencies(law: ContactLaw, m_eff: float, inertia_factor: float, stiffness: float,
                        roll_arm2: float = 0.0) -> tuple[float, float]:
    """Undamped normal and tangential angular frequencies of one contact (rad/s) [D].

    Normal: ω_n = √(K/m*). Tangential: the contact point of a particle with I = α m R² rolling on its partner
    responds with mass m* α/(1+α) (2/7 m* for spheres, 1/3 m* for discs), so ω_t² = K_t (1+α)/(α m*).
    Rolling (μ_r > 0): the rolling spring turns the two particles against each other with the rotational
    stiffness K_r R*², so ω_r² = K_r R*² (1/I_i + 1/I_j) = K_r roll_arm2 with roll_arm2 = R*² (1/I_i + 1/I_j).
    The tangential and rolling springs act on the same motions (slip and rotation), so the highest frequency of
    the two together is at most √(ω_t² + ω_r²) (the largest eigenvalue of a sum of two stiffness matrices is at
    most the sum of theirs); that is the second value returned.
    `stiffness` is the linear K, or for Hertz the effective linear stiffness at the reference overlap.
    """
    kt = law.tangential_stiffness_ratio * stiffness
    wt2 = kt * (1.0 + inertia_factor) / (inertia_factor * m_eff)
    if law.rolling_friction > 0.0:
        wt2 += law.rolling_stiffness_ratio * stiffness * roll_arm2
    return math.sqrt(stiffness / m_eff), math.sqrt(wt2)


def damping_rates(law: ContactLaw, m_eff: float, inertia_factor: float, dashpot: float,
                  roll_arm2: float = 0.0) -> tuple[float, float]:
    """Normal and tangential damping rates γ = C/m of one contact (1/s) [D], on the masses of angular_frequencies:
    γ_n = C/m*, γ_t = C_t (1+α)/(α m*) with C_t = tangential_damping_ratio × C, plus the rolling dashpot's
    C_r roll_arm2 (C_r = rolling_damping_ratio × C) when rolling resistance is on (a sum bounds the pair's, as there).
    `dashpot` is C, or for Hertz its value at the reference overlap."""
    gamma_t = law.tangential_damping_ratio * dashpot * (1.0 + inertia_factor) / (inertia_factor * m_eff)
    if law.rolling_friction > 0.0:
        gamma_t += law.rolling_damping_ratio * dashpot * roll_arm2
    return dashpot / m_eff, gamma_t


def stable_step(omega: float, gamma: float) -> float:
    """The largest stable step (s) of the explicit central-difference scheme on a damped oscillator of undamped
    angular frequency ω (rad/s) and damping rate γ = C/m (1/s): Δt = (2/ω)(√(1 + ζ²) − ζ), ζ = γ/(2ω) (Belytschko,
    Liu & Moran, Nonlinear Finite Elements for Continua and Structures, 2000, §6.2 [R]); 2/ω undamped, 2/γ when
    the dashpot dominates. Written as 2/(ω(√(1 + ζ²) + ζ)) so that a large ζ does not cancel."""
    zeta = gamma / (2.0 * omega)
    return 2.0 / (omega * (math.sqrt(1.0 + zeta * zeta) + zeta))


@nb.njit(cache=True, fastmath=True, inline="always")
def follow_normal(sx, sy, sz, nx, ny, nz, rotate, k, cap):
    """A contact's displacement history (tangential s or rolling ξ_r) carried to the tangent plane of the new normal
    n: projected onto it (as LAMMPS gran/hooke/history does; keeping the old length instead can turn a history that
    has come to lie along n into a spurious spring), or with `rotate` projected and scaled back to its old length
    when its normal part matters, k |s·n| > FRAME_EPS × cap (k the spring, cap the Coulomb limit), and left as it is
    otherwise (LAMMPS granular). Returns the new (sx, sy, sz)."""
    sn = sx * nx + sy * ny + sz * nz
    if rotate != 0.0:
        if abs(sn) * k > FRAME_EPS * cap:
            mag = math.sqrt(sx * sx + sy * sy + sz * sz)
            sx -= sn * nx
            sy -= sn * ny
            sz -= sn * nz
            pm = math.sqrt(sx * sx + sy * sy + sz * sz)
            scale = mag / pm if pm > 0.0 else 0.0
            sx *= scale
            sy *= scale
            sz *= scale
    else:
        sx -= sn * nx
        sy -= sn * ny
        sz -= sn * nz
    return sx, sy, sz


@nb.njit(cache=True, fastmath=True, inline="always")
def pair_force(kn, kt, an, bn, at, bt, mu, hertz, onset, fabs, rotate, meff, reff, delta, nx, ny, nz, vrx, vry, vrz,
               sx, sy, sz, new, dt):
    """Force on particle i from one contact, and the updated tangential history.

    kn ... rotate are the packed law's slots KN ... HERTZ, ONSET, FABS, ROTATE (passed as scalars so that the
    kernels keep them in registers).
    `new` is True on the first step of a contact. n = (nx, ny, nz) is the unit normal from partner to i; vr the
    contact-point velocity of i relative to the partner; s the tangential displacement history. Returns
    (fx, fy, fz, ftx, fty, ftz, sx, sy, sz, fn): the total force on i, its tangential part (for the torque), the
    new history and the normal force F_n (positive in compression; for the rolling cap).
    """
    cn = an * meff
    ct = at * meff
    if bn != 0.0 or bt != 0.0:  # (a damping rate alone, C = m* γ_n, needs no √m*)
        sm = math.sqrt(meff)
        cn += bn * sm
        ct += bt * sm
    if hertz != 0.0:
        h = math.sqrt(delta * reff)
        kn *= h
        kt *= h
        cn *= h
        ct *= h
    vn = vrx * nx + vry * ny + vrz * nz
    if hertz == 0.0 and onset != 0.0:
        # The linear dashpot switches on (off) with a jump C v_n when a contact opens (closes) inside a step, an
        # O(dt) error in ε that depends on where in the step it happens. Weight it by the part of the steps the
        # contact really lasted [D]: on the first step 1/2 + δ/(|v_n| dt) (≤ 3/2: it also stands for the part of
        # the step before, which saw no overlap), and likewise on the last step of a separating contact.
        avn = abs(vn)
        if new:
            cn *= 0.5 + (delta / (avn * dt) if delta < avn * dt else 1.0)
        elif vn > 0.0 and delta < vn * dt:
            cn *= 0.5 + delta / (vn * dt)
    fn = kn * delta - cn * vn
    # tangential relative velocity
    vtx = vrx - vn * nx
    vty = vry - vn * ny
    vtz = vrz - vn * nz
    fmax = mu * (abs(fn) if fabs != 0.0 else max(fn, 0.0))
    # history: carried to the new tangent plane (follow_normal), then this step's slip added
    sx, sy, sz = follow_normal(sx, sy, sz, nx, ny, nz, rotate, kt, fmax)
    sx += vtx * dt
    sy += vty * dt
    sz += vtz * dt
    ftx = -(kt * sx + ct * vtx)
    fty = -(kt * sy + ct * vty)
    ftz = -(kt * sz + ct * vtz)
    ft2 = ftx * ftx + fty * fty + ftz * ftz
    if ft2 > fmax * fmax:
        if ft2 > 0.0:
            ratio = fmax / math.sqrt(ft2)
            if kt > 0.0:
                a = ct / kt
                sx = ratio * (sx + a * vtx) - a * vtx
                sy = ratio * (sy + a * vty) - a * vty
                sz = ratio * (sz + a * vtz) - a * vtz
            ftx *= ratio
            fty *= ratio
            ftz *= ratio
    return (fn * nx + ftx, fn * ny + fty, fn * nz + ftz, ftx, fty, ftz, sx, sy, sz, fn)


@nb.njit(cache=True, fastmath=True, inline="always")
def rolling_torque(kr, ar, br, mur, hertz, fabs, rotate, meff, reff, delta, fn, nx, ny, nz, wx, wy, wz, rx, ry, rz,
                   dt):
    """Rolling-resistance torque on particle i from one contact (LAMMPS `rolling sds`, module docstring), and the
    updated rolling history.

    kr, ar, br, mur are the packed law's rolling slots (C_r = ar m* + br √m*), fabs its friction-limit flag, rotate
    its history flag (the rolling displacement follows the turning normal as the tangential one does: projected
    onto the tangent plane, or with `rotate` projected and rescaled to its length when its normal part matters, as
    LAMMPS does); fn the contact's normal force (the cap is μ_r max(F_n, 0), or μ_r |F_n|, as for the tangential
    force); w = ω_i − ω_j; r the rolling displacement history.
    Returns (tx, ty, tz, rx, ry, rz): the torque on i (the partner gets −t) and the new history.
    """
    sm = math.sqrt(meff)
    gr = ar * meff + br * sm
    # C_r/K_r for the slider's reset (unchanged by Hertz: both scale by √(δR*)), from the law's invariant ratios
    a = (ar / kr) * meff + (br / kr) * sm if kr > 0.0 else 0.0
    if hertz != 0.0:
        h = math.sqrt(delta * reff)
        kr *= h
        gr *= h
    frcrit = mur * (abs(fn) if fabs != 0.0 else max(fn, 0.0))
    # v_rl = R* (ω_i − ω_j) × n
    vx = reff * (wy * nz - wz * ny)
    vy = reff * (wz * nx - wx * nz)
    vz = reff * (wx * ny - wy * nx)
    rx, ry, rz = follow_normal(rx, ry, rz, nx, ny, nz, rotate, kr, frcrit)
    rx += vx * dt
    ry += vy * dt
    rz += vz * dt
    fx = -(kr * rx + gr * vx)
    fy = -(kr * ry + gr * vy)
    fz = -(kr * rz + gr * vz)
    f2 = fx * fx + fy * fy + fz * fz
    if f2 > frcrit * frcrit:
        if rx * rx + ry * ry + rz * rz > 0.0 and kr > 0.0:
            # ξ_r = −(cap F_r/|F_r| + C_r v_rl)/K_r (LAMMPS), written as for the tangential history: one division
            ratio = frcrit / math.sqrt(f2)
            rx = ratio * (rx + a * vx) - a * vx
            ry = ratio * (ry + a * vy) - a * vy
            rz = ratio * (rz + a * vz) - a * vz
            fx *= ratio
            fy *= ratio
            fz *= ratio
        else:
            fx = 0.0
            fy = 0.0
            fz = 0.0
    # torque R* n × F_r
    return (reff * (ny * fz - nz * fy), reff * (nz * fx - nx * fz), reff * (nx * fy - ny * fx), rx, ry, rz)


@nb.njit(cache=True, fastmath=True, inline="always")
def contact_force(law, meff, reff, delta, nx, ny, nz, vrx, vry, vrz, wx, wy, wz, hist, k, new, dt):
    """The whole contact of one pair (or particle and wall) from a packed law (ContactLaw.packed(), LAW_SIZE
    slots): normal, tangential and rolling. For kernels in other modules; the integrator calls pair_force and
    rolling_torque with the slots unpacked once.

    meff, reff: reduced mass and radius (a wall: the particle's); delta the overlap (> 0); n the unit normal from
    the partner to i; vr the contact-point velocity of i relative to the partner, v_i − v_j + n × (R_i ω_i +
    R_j ω_j); w = ω_i − ω_j; hist[k] the contact's history row (a pool row of hopper.dem.history: tangential
    displacement 0-2, rolling 3-5 when the pool has them), read and updated in place; new: the contact has just
    closed (its row just taken, zero). Returns (fx, fy, fz, ftx, fty, ftz, tx, ty, tz): the force on i, its
    tangential part (its torque on i is −a_i n × F_t, on j −a_j n × F_t, with the lever a = R, or R − δ/2 for a
    pair with torque_arm "contact_point") and the rolling torque on i (−t on j).
    """
    fx, fy, fz, ftx, fty, ftz, s0, s1, s2, fn = pair_force(
        law[KN], law[KT], law[AN], law[BN], law[AT], law[BT], law[MU], law[HERTZ], law[ONSET], law[FABS],
        law[ROTATE], meff, reff, delta, nx, ny, nz, vrx, vry, vrz, hist[k, 0], hist[k, 1], hist[k, 2], new, dt)
    hist[k, 0] = s0
    hist[k, 1] = s1
    hist[k, 2] = s2
    tx = 0.0
    ty = 0.0
    tz = 0.0
    if law[MUR] > 0.0:
        tx, ty, tz, r0, r1, r2 = rolling_torque(law[KR], law[AR], law[BR], law[MUR], law[HERTZ], law[FABS],
                                                law[ROTATE], meff, reff, delta, fn, nx, ny, nz, wx, wy, wz,
                                                hist[k, 3], hist[k, 4], hist[k, 5], dt)
        hist[k, 3] = r0
        hist[k, 4] = r1
        hist[k, 5] = r2
    return fx, fy, fz, ftx, fty, ftz, tx, ty, tz
