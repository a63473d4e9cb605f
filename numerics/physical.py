"""Physical (SI) units: a real contact -> (lam, alpha, beta) and scales, and back.

The dimensional problem (docs/design.md section 1): a rigid cylinder of radius R with the pattern
(b/2) cos(pi x/a + phase) on its surface, load L per unit length, on a thin Winkler coating
(thickness l_s, shear modulus G, Poisson ratio nu) sliding at speed v in a liquid of
viscosity eta:

    d/dx (h^3 p' - 6 eta v h) = 0,   h = x^2/(2R) + (b/2) cos(pi x/a + phase) - c + K p,
    K = l_s (1 - 2 nu) / (2 G (1 - nu)),   int p dx = L.

Scales (the smooth dry contact, b = v = 0): half-length ell = (3 L R K/2)^(1/3), heights and
c in ell^2/(2R), pressure in 3L/(4 ell). Substituting x = ell X, h = (ell^2/2R) H,
p = (3L/4ell) P gives the toolkit's problem with

    lam = 32 eta v R^2/(L ell^2)                 (h^3 p' against 6 eta v h: 6*8*4/(2*3) = 32)
    alpha = a/ell,  beta = 2 R b/ell^2            (the pattern in units of ell^2/(2R))
    K (3L/4ell) = ell^2/(2R)  <=>  ell^3 = 3LRK/2 (the coating term has unit coefficient)
    int P dX = 4/3                                (L/(ell * 3L/(4 ell)) = 4/3)

and friction mu_dim = D/L = (ell/2R) * mu, mu the toolkit's rescaled mu 2R/ell; the friction
force per unit length is mu_dim L.

Inputs here: ``amplitude`` is the cosine amplitude b/2 of the pattern (half its peak-to-valley
height), ``wavelength`` its full period 2a.

Validity warnings (:class:`PhysicalValidityWarning`, never errors): the Winkler (thin,
compressible layer) model needs l_s << ell, and is a poor model of a nearly incompressible
layer (nu -> 1/2, where the local response vanishes and the nonlocal one takes over); the
lubrication approximation needs gentle pattern slopes pi b/(2a) << 1 and ell << R; and the
solver is tested only inside :data:`softlube.numerics.reference_problems.BOX`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .params import ALPHA_MIN, Params, check_finite, check_positive
from .reference_problems import BOX

__all__ = [
    "Contact",
    "DimensionalResult",
    "PhysicalValidityWarning",
    "Scales",
    "contact_from_params",
    "dimensional",
    "dimensional_from_scalars",
    "solve_physical",
]

#: l_s/ell above which the thin-layer (Winkler) approximation is stretched.
WINKLER_RATIO = 0.1
#: Poisson ratio above which the compressible Winkler response is a poor model.
NEAR_INCOMPRESSIBLE = 0.45
#: Largest pattern slope pi b/(2a) and ell/R for the thin-film (lubrication) approximation.
MAX_SLOPE = 0.1


class PhysicalValidityWarning(UserWarning):
    """A modelling assumption is stretched, or the parameters leave the tested box."""


@dataclass(frozen=True)
class Scales:
    """The smooth dry contact's scales (SI units).

    compliance K = l_s(1-2nu)/(2G(1-nu)) [m/Pa]; half_length ell = (3LRK/2)^(1/3) [m];
    pressure 3L/(4 ell) [Pa]; depth ell^2/(2R) [m] (heights and c); radius R [m];
    load L [N/m]."""

    compliance: float
    half_length: float
    pressure: float
    depth: float
    radius: float
    load: float

    def to_dict(self) -> dict:
        return {
            "compliance_m_per_Pa": self.compliance,
            "half_length_m": self.half_length,
            "pressure_scale_Pa": self.pressure,
            "depth_scale_m": self.depth,
            "radius_m": self.radius,
            "load_N_per_m": self.load,
        }


@dataclass(frozen=True)
class Contact:
    """A real contact in SI units, validated on construction.

    radius [m], load [N/m] (per unit length of the cylinder), viscosity [Pa s], speed [m/s],
    thickness l_s [m], shear_modulus G [Pa], poisson nu in [0, 0.5), amplitude b/2 [m]
    (cosine amplitude of the pattern; 0 for a smooth cylinder), wavelength 2a [m] (required
    when amplitude != 0), phase [rad]."""

    radius: float
    load: float
    viscosity: float
    speed: float
    thickness: float
    shear_modulus: float
    poisson: float
    amplitude: float = 0.0
    wavelength: float | None = None
    phase: float = 0.0

    def __post_init__(self):
        for name in ("radius", "load", "viscosity", "speed", "thickness", "shear_modulus"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        nu = check_finite("poisson", self.poisson)
        if not 0.0 <= nu < 0.5:
            raise ValueError(f"poisson must be in [0, 0.5) (compressible coating), got {nu!r}")
        object.__setattr__(self, "poisson", nu)
        amp = check_finite("amplitude", self.amplitude)
        if amp < 0.0:
            raise ValueError(
                f"amplitude must be >= 0 (use phase to shift the pattern), got {amp!r}"
            )
        object.__setattr__(self, "amplitude", amp)
        if self.wavelength is None:
            if amp != 0.0:
                raise ValueError(
                    "wavelength must be given (a finite number > 0) when amplitude > 0"
                )
        else:
            object.__setattr__(self, "wavelength", check_positive("wavelength", self.wavelength))
        object.__setattr__(self, "phase", check_finite("phase", self.phase))

    # ---- scales and parameters -------------------------------------------------------------
    def _representable(
        self, what: str, value: float, inputs: tuple, zero_ok=False, least=0.0
    ) -> float:
        """``value`` if it is a finite double (> least, or 0 with ``zero_ok``), else a
        ValueError naming the SI inputs it is computed from (not the dimensionless symptom,
        such as "lam must be > 0, got 0.0")."""
        if math.isfinite(value) and (value > least or (zero_ok and value == 0.0)):
            return value
        given = ", ".join(f"{k}={getattr(self, k)!r}" for k in inputs)
        how = "overflows" if value == math.inf or math.isnan(value) else "underflows to 0"
        raise ValueError(
            f"{what} {how} in double precision for {given}: these SI quantities are too "
            "extreme for one contact"
        )

    def scales(self) -> Scales:
        """The smooth dry contact's scales (K, ell, 3L/(4 ell), ell^2/(2R)); ValueError naming
        the SI quantities if one of them is not representable."""
        nu = self.poisson
        coat = ("thickness", "shear_modulus", "poisson")
        K = self._representable(
            "the compliance K = l_s (1 - 2 nu)/(2 G (1 - nu))",
            self.thickness * (1.0 - 2.0 * nu) / (2.0 * self.shear_modulus * (1.0 - nu)),
            coat,
        )
        ell = self._representable(
            "the contact half-length ell = (3 L R K/2)^(1/3)",
            (1.5 * self.load * self.radius * K) ** (1.0 / 3.0),
            ("load", "radius", *coat),
        )
        return Scales(
            compliance=K,
            half_length=ell,
            pressure=self._representable(
                "the pressure scale 3 L/(4 ell)", 0.75 * self.load / ell, ("load", "radius", *coat)
            ),
            depth=self._representable(
                "the depth scale ell^2/(2 R)",
                ell * ell / (2.0 * self.radius),
                ("load", "radius", *coat),
            ),
            radius=self.radius,
            load=self.load,
        )

    def params(self, warn: bool = True) -> Params:
        """(lam, alpha, beta, phase); warns (PhysicalValidityWarning) where an assumption is
        stretched or the parameters leave the tested box (``warn=False``: silent)."""
        s = self.scales()
        ell = s.half_length
        scale = ("load", "radius", "thickness", "shear_modulus", "poisson")
        r = self.radius / ell  # r * r, not r ** 2: a float power raises OverflowError
        lam = self._representable(
            "the speed lam = 32 eta v R^2/(L ell^2)",
            32.0 * self.viscosity * self.speed * r * r / self.load,
            ("viscosity", "speed", *scale),
        )
        if self.wavelength is None:
            alpha = 1.0  # irrelevant for a smooth cylinder (beta = 0)
        else:
            alpha = self._representable(
                "the pattern half-wavelength alpha = a/ell",
                0.5 * self.wavelength / ell,
                ("wavelength", *scale),
                least=ALPHA_MIN,
            )
        beta = self._representable(
            "the pattern amplitude beta = 2 R b/ell^2",
            2.0 * (self.radius / ell) * (2.0 * self.amplitude / ell),
            ("amplitude", *scale),
            zero_ok=self.amplitude == 0.0,
        )
        p = Params(lam, alpha, beta, self.phase)
        if warn:
            for message in self.validity_issues(p, s):
                warnings.warn(message, PhysicalValidityWarning, stacklevel=2)
        return p

    def validity_issues(
        self, params: Params | None = None, scales: Scales | None = None
    ) -> list[str]:
        """Messages for every stretched assumption (empty when none): see the module docstring."""
        s = scales or self.scales()
        p = params or self.params(warn=False)
        out = []
        ratio = self.thickness / s.half_length
        if ratio > WINKLER_RATIO:
            out.append(
                f"coating thickness {self.thickness:.3g} m is {ratio:.2g} x the contact "
                f"half-length {s.half_length:.3g} m (> {WINKLER_RATIO}): the thin-layer "
                "(Winkler) model is stretched"
            )
        if self.poisson > NEAR_INCOMPRESSIBLE:
            out.append(
                f"poisson = {self.poisson:g} > {NEAR_INCOMPRESSIBLE}: the coating is nearly "
                "incompressible, where the local (Winkler) response (1 - 2 nu) vanishes "
                "and a nonlocal response dominates"
            )
        if s.half_length / self.radius > MAX_SLOPE:
            out.append(
                f"contact half-length / radius = {s.half_length / self.radius:.2g} > "
                f"{MAX_SLOPE}: the parabolic (thin-film) approximation is stretched"
            )
        if self.wavelength is not None and self.amplitude > 0:
            slope = math.pi * self.amplitude / (0.5 * self.wavelength)
            if slope > MAX_SLOPE:
                out.append(
                    f"pattern slope pi b/(2a) = {slope:.2g} > {MAX_SLOPE}: the lubrication "
                    "approximation on the pattern is stretched"
                )
        lo, hi = BOX["log10_lam"]
        if not lo <= math.log10(p.lam) <= hi:
            out.append(f"lam = {p.lam:.3g} is outside the tested box [1e{lo:g}, 1e{hi:g}]")
        if p.beta != 0.0:
            if not BOX["alpha"][0] <= p.alpha <= BOX["alpha"][1]:
                out.append(f"alpha = {p.alpha:.3g} is outside the tested box {list(BOX['alpha'])}")
            if not BOX["beta"][0] <= p.beta <= BOX["beta"][1]:
                out.append(f"beta = {p.beta:.3g} is outside the tested box {list(BOX['beta'])}")
        return out

    def to_dict(self) -> dict:
        return {
            "radius_m": self.radius,
            "load_N_per_m": self.load,
            "viscosity_Pa_s": self.viscosity,
            "speed_m_per_s": self.speed,
            "thickness_m": self.thickness,
            "shear_modulus_Pa": self.shear_modulus,
            "poisson": self.poisson,
            "amplitude_m": self.amplitude,
            "wavelength_m": self.wavelength,
            "phase": self.phase,
        }


def contact_from_params(
    params: Params,
    *,
    radius: float,
    load: float,
    viscosity: float,
    thickness: float,
    shear_modulus: float,
    poisson: float,
) -> Contact:
    """The inverse map: the Contact with the given coating, cylinder, load and liquid whose
    (lam, alpha, beta, phase) is ``params`` (speed, amplitude and wavelength solved for)."""
    base = Contact(
        radius=radius,
        load=load,
        viscosity=viscosity,
        speed=1.0,
        thickness=thickness,
        shear_modulus=shear_modulus,
        poisson=poisson,
    )
    s = base.scales()
    q = s.half_length / radius  # ratios multiplied, not float powers (OverflowError)
    speed = params.lam * load * q * q / (32.0 * viscosity)
    b = abs(params.beta) * s.half_length * q / 2.0
    phase = params.phase + (math.pi if params.beta < 0 else 0.0)
    return Contact(
        radius=radius,
        load=load,
        viscosity=viscosity,
        speed=speed,
        thickness=thickness,
        shear_modulus=shear_modulus,
        poisson=poisson,
        amplitude=0.5 * b,
        wavelength=2.0 * params.alpha * s.half_length if b else None,
        phase=phase if b else params.phase,
    )


@dataclass(frozen=True)
class DimensionalResult:
    """A solution in SI units.

    friction_coefficient mu = (ell/2R) * (mu 2R/ell); friction_force = mu L [N/m];
    min_film_thickness = min h, central_film_thickness = h(x = 0) (Solution.film_at: sixth
    order between the nodes), flux_film_thickness = h*
    (the film height where p' = 0) [m]; penetration_depth c [m] (negative: the cylinder
    floats above the undeformed coating); contact_half_length ell [m] (the smooth dry
    contact's); peak_pressure = max p [Pa]."""

    friction_coefficient: float
    friction_force: float
    min_film_thickness: float
    central_film_thickness: float
    flux_film_thickness: float
    penetration_depth: float
    contact_half_length: float
    peak_pressure: float

    def to_dict(self) -> dict:
        return {
            "friction_coefficient": self.friction_coefficient,
            "friction_force_N_per_m": self.friction_force,
            "min_film_thickness_m": self.min_film_thickness,
            "central_film_thickness_m": self.central_film_thickness,
            "flux_film_thickness_m": self.flux_film_thickness,
            "penetration_depth_m": self.penetration_depth,
            "contact_half_length_m": self.contact_half_length,
            "peak_pressure_Pa": self.peak_pressure,
        }


def dimensional(solution, scales: Scales) -> DimensionalResult:
    """SI outputs of a dimensionless ``Solution`` (x, p, h, c, h_star, mu) at ``scales``."""
    p, h = np.asarray(solution.p), np.asarray(solution.h)
    return dimensional_from_scalars(
        {
            "mu": solution.mu,
            "c": solution.c,
            "h_star": solution.h_star,
            "h_min": float(h.min()),
            "h_center": solution.film_at(0.0),
            "p_max": float(p.max()),
        },
        scales,
    )


def dimensional_from_scalars(d: dict, scales: Scales) -> DimensionalResult:
    """SI outputs from the dimensionless scalars mu, c, h_star, h_min, h_center = h(0) and
    p_max (e.g. a sweep record's result) at ``scales``."""
    mu = float(d["mu"]) * scales.half_length / (2.0 * scales.radius)
    return DimensionalResult(
        friction_coefficient=mu,
        friction_force=mu * scales.load,
        min_film_thickness=float(d["h_min"]) * scales.depth,
        central_film_thickness=float(d["h_center"]) * scales.depth,
        flux_film_thickness=float(d["h_star"]) * scales.depth,
        penetration_depth=float(d["c"]) * scales.depth,
        contact_half_length=scales.half_length,
        peak_pressure=float(d["p_max"]) * scales.pressure,
    )


def solve_physical(contact: Contact, tol: float = 1e-8, method: str = "newton"):
    """Solve a real contact: returns (Solution, DimensionalResult). Warns as
    :meth:`Contact.params` does."""
    from .solve import solve

    params = contact.params()
    sol = solve(params, tol=tol, method=method)
    return sol, dimensional(sol, contact.scales())
