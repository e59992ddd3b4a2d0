"""Parameters of the cylinder + wake oscillator + absorber model.

One typed, immutable object, :class:`Parameters`, holds everything a single
simulation needs: the structure, the flow, the wake oscillator, the NES and the
run settings.  Every field carries its unit, its source (paper or assumption,
see ``docs/model.md`` §5–§6) and its allowed range in :data:`FIELDS`; validation,
the command-line flags and their ``--help`` text are all generated from that
one table.  Derived quantities (omega, Omega, c_d, c_l, a, mu, k) are computed
in one place: the properties of :class:`Parameters`.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass
from typing import Callable

import numpy as np


class ParameterError(ValueError):
    """A parameter is outside its allowed range (the message names the field)."""


#: Most RK4 steps one trajectory may take (tau_end / dt); beyond it the step count
#: overflows the integrator's counters long before the run could finish.
MAX_STEPS = 10 ** 9


def is_number(value) -> bool:
    """A real number: Python's int and float, numpy's integer and floating scalars;
    never a bool (Python's or numpy's)."""
    if isinstance(value, (bool, np.bool_)):
        return False
    return isinstance(value, numbers.Real)


def _identity(name: str) -> str:
    return name


@dataclass(frozen=True)
class FieldSpec:
    unit: str
    help: str
    lo: float = -math.inf          # lower bound
    lo_open: bool = False          # True: value must be > lo; False: >= lo
    hi: float = math.inf
    unset_ok: bool = False         # NaN means "not given" (an absorber's own parameter)

    def check(self, name: str, value: float) -> None:
        if type(value) is not float:  # the common case first
            if not is_number(value):
                raise ParameterError(f"{name}: expected a number, got {value!r}")
            try:
                value = float(value)
            except OverflowError:
                value = math.inf if value > 0 else -math.inf
        if self.unset_ok and math.isnan(value):
            return
        if not math.isfinite(value):
            raise ParameterError(f"{name}: must be a finite number, got {value!r} "
                                 f"(allowed: {self.range_text()})")
        ok_lo = value > self.lo if self.lo_open else value >= self.lo
        if not (ok_lo and value <= self.hi):
            raise ParameterError(f"{name} = {value!r} is out of range; allowed: {self.range_text()}")

    def range_text(self) -> str:
        if self.lo == -math.inf and self.hi == math.inf:
            return "any finite number"
        left = f"{'>' if self.lo_open else '>='} {self.lo:g}"
        if self.hi == math.inf:
            return left
        return f"{left} and <= {self.hi:g}"


@dataclass(frozen=True)
class ChoiceSpec:
    """A field holding one name out of ``choices`` (the absorber)."""

    unit: str
    help: str
    choices: tuple[str, ...]

    def check(self, name: str, value) -> None:
        if value not in self.choices:
            raise ParameterError(f"{name} = {value!r} is not an absorber; allowed: {self.range_text()}")

    def range_text(self) -> str:
        return ", ".join(self.choices)


#: The absorbers (docs/model.md §16): the paper's rotational NES, a linear tuned mass
#: damper and a cubic (translational) NES of the same mass m_r m.
ABSORBERS = ("rotational", "tmd", "cubic")

#: The parameters each absorber needs besides m_r (given, not NaN, when it is chosen).
ABSORBER_FIELDS = {"rotational": ("r_r", "zeta_theta"), "tmd": ("f", "zeta_a"),
                   "cubic": ("zeta_a", "kappa")}
#: Every field that belongs to one absorber (its parameters and its initial coordinate).
ABSORBER_ONLY = {"rotational": ("r_r", "zeta_theta", "theta0", "theta_dot0"),
                 "tmd": ("f", "zeta_a", "xi0", "xi_dot0"),
                 "cubic": ("zeta_a", "kappa", "xi0", "xi_dot0")}


def _pos(unit: str, help: str) -> FieldSpec:
    return FieldSpec(unit, help, lo=0.0, lo_open=True)


def _nonneg(unit: str, help: str) -> FieldSpec:
    return FieldSpec(unit, help, lo=0.0)


def _any(unit: str, help: str) -> FieldSpec:
    return FieldSpec(unit, help)


#: Every field of :class:`Parameters`: unit, meaning (with its source) and range.
FIELDS: dict[str, FieldSpec] = {
    # structure (paper, after Dai et al. 2017)
    "m": _pos("kg/m", "cylinder mass per unit length (paper: 0.044)"),
    "omega0": _pos("rad/s", "natural frequency sqrt(k/m) of the bare cylinder (paper: 62.8)"),
    "zeta": _nonneg("-", "structural damping ratio, held for every m_r (paper: 0.0013)"),
    # fluid and wake oscillator (paper, after Facchinetti et al. 2004)
    "rho": _nonneg("kg/m^3", "fluid density (paper: 1.225)"),
    "D": _pos("m", "cylinder diameter (ASSUMED 0.03: the paper never gives D)"),
    "C_D": _nonneg("-", "mean sectional drag coefficient (paper: 1.2)"),
    "C_L0": _nonneg("-", "lift coefficient of the fixed cylinder (paper: 0.3)"),
    "St": _pos("-", "Strouhal number (paper: 0.2)"),
    "lam": _nonneg("-", "van der Pol parameter lambda (paper: 0.24)"),
    "A0": _any("-", "acceleration-coupling coefficient A_0 (paper: 15)"),
    "U": _nonneg("m/s", "free-stream flow speed (not given by the paper)"),
    # NES
    "m_r": _nonneg("-", "NES mass ratio m_n/m"),
    "r_r": _pos("-", "NES radius ratio r_0/D"),
    "zeta_theta": _nonneg("-", "NES angular damping ratio c_theta/(2 m_n r_0^2 omega)"),
    # the absorber (docs/model.md §16); m_r is its mass ratio whichever it is
    "absorber": ChoiceSpec("-", "absorber: the paper's rotational NES, a linear tuned mass damper "
                                "(tmd) or a cubic translational NES (cubic)", ABSORBERS),
    "f": FieldSpec("-", "TMD tuning ratio omega_a/omega, omega_a = sqrt(k_a/m_a) (tmd only)",
                   lo=0.0, lo_open=True, unset_ok=True),
    "zeta_a": FieldSpec("-", "TMD: c_a/(2 m_a omega_a); cubic NES: c_a/(2 m_a omega) "
                             "(tmd and cubic)", lo=0.0, unset_ok=True),
    "kappa": FieldSpec("-", "cubic NES stiffness k_3 D^2/(m_a omega^2) (cubic only)",
                       lo=0.0, unset_ok=True),
    # run (paper, Sec. 3)
    "tau_end": _pos("-", "dimensionless end time tau = omega t (paper: 2000)"),
    "dt": _pos("-", "RK4 time step in tau (paper: 0.1)"),
    "tau_permanent": _nonneg("-", "start of the permanent regime in tau (paper: 1000)"),
    "eta0": _any("-", "initial eta = y/D (paper: 0.01)"),
    "eta_dot0": _any("-", "initial d(eta)/d(tau) (paper: 0)"),
    "theta0": _any("rad", "initial NES angle (paper: pi/2)"),
    "theta_dot0": _any("-", "initial d(theta)/d(tau) in rad per unit tau (paper: 0)"),
    "xi0": _any("-", "initial xi = (y_a - y)/D of the tmd or cubic absorber"),
    "xi_dot0": _any("-", "initial d(xi)/d(tau) of the tmd or cubic absorber"),
    "q0": _any("-", "initial wake variable q = 2 C_L/C_L0 (paper: 0)"),
    "q_dot0": _any("-", "initial d(q)/d(tau) (paper: 0)"),
}

#: Names of the six state variables, in the integrator's order.
STATE_NAMES = ("eta", "eta_dot", "theta", "theta_dot", "q", "q_dot")


@dataclass(frozen=True)
class Parameters:
    """All inputs of one simulation; SI units for dimensional fields.

    Defaults are the paper's values (Sec. 3) plus the assumed diameter
    ``D = 0.03 m``; ``U`` defaults to the flow speed at which Omega = 1 for
    ``m_r = 0``.  Construct with keywords; :meth:`replace` gives a modified
    copy.  Construction validates every field (:class:`ParameterError`).
    """

    m: float = 0.044
    omega0: float = 62.8
    zeta: float = 0.0013
    rho: float = 1.225
    D: float = 0.03
    C_D: float = 1.2
    C_L0: float = 0.3
    St: float = 0.2
    lam: float = 0.24
    A0: float = 15.0
    U: float = 1.5
    m_r: float = 0.1
    r_r: float = 0.05
    zeta_theta: float = 0.05
    absorber: str = "rotational"
    f: float = math.nan
    zeta_a: float = math.nan
    kappa: float = math.nan
    tau_end: float = 2000.0
    dt: float = 0.1
    tau_permanent: float = 1000.0
    eta0: float = 0.01
    eta_dot0: float = 0.0
    theta0: float = math.pi / 2
    theta_dot0: float = 0.0
    xi0: float = 0.0
    xi_dot0: float = 0.0
    q0: float = 0.0
    q_dot0: float = 0.0

    def __post_init__(self) -> None:
        values = check_fields({f.name: getattr(self, f.name) for f in dataclasses.fields(self)})
        for name, value in values.items():  # numpy scalars and ints become Python floats
            if type(getattr(self, name)) is not type(value):
                object.__setattr__(self, name, value)

    def replace(self, **changes: float) -> "Parameters":
        """A copy with some fields changed, validated as :class:`Parameters` would validate
        it: the changed fields, then the rules between fields and the derived quantities
        (the unchanged fields were checked when this one was made).  The optimiser and the
        sweeps make one per trajectory; checking all 23 fields again each time cost
        a PSO run about a tenth of its time."""
        unknown = set(changes) - FIELDS.keys()
        if unknown:
            raise TypeError(f"Parameters.replace: unknown fields {sorted(unknown)}")
        values = dict(self.__dict__)
        # in the order construction checks them (the same first error)
        values.update(_check_each({name: changes[name] for name in FIELDS if name in changes}))
        _check_between(values, _identity)
        new = object.__new__(Parameters)
        new.__dict__.update(values)
        return new

    def asdict(self) -> dict[str, float | str]:
        return dataclasses.asdict(self)

    def record(self) -> dict[str, float | str]:
        """The fields this absorber's run uses, by name (for reports and JSON output): all
        but the other absorbers' own fields.  A rotational-NES record is the paper's
        parameter set, without the absorber's name; a tmd or cubic record names it."""
        skip = {name for kind, names in ABSORBER_ONLY.items() if kind != self.absorber
                for name in names} - set(ABSORBER_ONLY[self.absorber])
        if self.absorber == "rotational":
            skip.add("absorber")
        return {k: v for k, v in dataclasses.asdict(self).items() if k not in skip}

    # ---- derived quantities: the one place they are computed ----------------
    @property
    def a(self) -> float:
        """Mass fraction a = m_r / (1 + m_r) [-]."""
        return self.m_r / (1.0 + self.m_r)

    @property
    def omega(self) -> float:
        """Natural frequency with the NES mass, omega0 / sqrt(1 + m_r) [rad/s] (k fixed)."""
        return self.omega0 / math.sqrt(1.0 + self.m_r)

    @property
    def k(self) -> float:
        """Stiffness k = m omega0^2 [N/m per m], fixed for every m_r."""
        return self.m * self.omega0 ** 2

    @property
    def omega_f(self) -> float:
        """Strouhal shedding frequency 2 pi St U / D [rad/s]."""
        return 2.0 * math.pi * self.St * self.U / self.D

    @property
    def Omega(self) -> float:
        """Frequency ratio omega_f / omega [-]."""
        return self.omega_f / self.omega

    @property
    def mu(self) -> float:
        """Mass ratio (m + m_n) / (rho D^2) [-] (Facchinetti's mu); inf when rho = 0."""
        return math.inf if self.rho == 0 else self.m * (1.0 + self.m_r) / (self.rho * self.D ** 2)

    @property
    def c_d(self) -> float:
        """Fluid damping rho D C_D U / (2 (m + m_n) omega) [-]."""
        return self.rho * self.D * self.C_D * self.U / (2.0 * self.m * (1.0 + self.m_r) * self.omega)

    @property
    def c_l(self) -> float:
        """Lift coupling rho C_L0 U^2 / (4 (m + m_n) omega^2) [-].

        Dimensionless form of the paper's Eq. (2) lift term: the paper writes an
        extra factor D, which would give units of length (docs/model.md §3.2).
        """
        return self.rho * self.C_L0 * self.U ** 2 / (4.0 * self.m * (1.0 + self.m_r) * self.omega ** 2)

    @property
    def initial_state(self) -> tuple[float, float, float, float, float, float]:
        """(eta, eta', x, x', q, q') at tau = 0, x the absorber's coordinate: theta for
        the rotational NES, xi for the tmd and cubic absorbers."""
        if self.absorber == "rotational":
            return (self.eta0, self.eta_dot0, self.theta0, self.theta_dot0, self.q0, self.q_dot0)
        return (self.eta0, self.eta_dot0, self.xi0, self.xi_dot0, self.q0, self.q_dot0)

    def derived(self) -> dict[str, float]:
        """The derived quantities by name (for reports and JSON output)."""
        return {"a": self.a, "omega": self.omega, "k": self.k, "omega_f": self.omega_f,
                "Omega": self.Omega, "mu": self.mu, "c_d": self.c_d, "c_l": self.c_l}


def _numpydoc_fields() -> str:
    """The numpydoc ``Parameters`` section of :class:`Parameters`, from :data:`FIELDS`: each
    field's type, default, unit, meaning and allowed range (one source for the docs and the
    checks)."""
    lines = ["", "    Parameters", "    ----------"]
    for f in dataclasses.fields(Parameters):
        spec = FIELDS[f.name]
        kind = "str" if isinstance(spec, ChoiceSpec) else "float"
        lines.append(f"    {f.name} : {kind}, default {f.default!r}")
        lines.append(f"        {spec.help} [{spec.unit}]; allowed: {spec.range_text()}.")
    return "\n".join(lines) + "\n"


Parameters.__doc__ += _numpydoc_fields()


#: Derived quantities that must be finite: name -> (formula, fields it depends on).
_DERIVED = {
    "omega": ("omega0 / sqrt(1 + m_r)", ("omega0", "m_r")),
    "omega_f": ("2 pi St U / D", ("St", "U", "D")),
    "Omega": ("omega_f / omega", ("St", "U", "D", "omega0", "m_r")),
    "c_d": ("rho D C_D U / (2 m (1 + m_r) omega)", ("rho", "D", "C_D", "U", "m", "m_r", "omega0")),
    "c_l": ("rho C_L0 U^2 / (4 m (1 + m_r) omega^2)", ("rho", "C_L0", "U", "m", "m_r", "omega0")),
    "a": ("m_r / (1 + m_r)", ("m_r",)),
    "k": ("m omega0^2", ("m", "omega0")),
}


def check_fields(values: dict, label: Callable[[str], str] = _identity) -> dict[str, float]:
    """Validate the fields ``values`` of :class:`Parameters` (all of them) and return
    them as Python floats; raise :class:`ParameterError` on the first problem.

    ``label`` turns a field name into the name the user typed (the command line
    passes ``--tau-end`` for ``tau_end``); every message uses it.
    """
    out = _check_each(values, label)
    _check_between(out, label)
    return out


def _check_each(values: dict, label: Callable[[str], str] = _identity) -> dict[str, float]:
    """Each of ``values`` against its field's range, in their order; as Python floats
    (the absorber's name as it is)."""
    out = {}
    for name, value in values.items():
        FIELDS[name].check(label(name), value)
        out[name] = value if name == "absorber" else float(value)
    return out


def _check_between(out: dict[str, float], label: Callable[[str], str]) -> None:
    """The rules between fields (the run's time grid) and the derived quantities, on
    checked float fields; raise :class:`ParameterError` on the first problem."""
    L = label
    missing = [name for name in ABSORBER_FIELDS[out["absorber"]] if math.isnan(out[name])]
    if missing:  # every missing one in the one message
        raise ParameterError(", ".join(f"{L(n)} (allowed: {FIELDS[n].range_text()})" for n in missing)
                             + f" {'is' if len(missing) == 1 else 'are'} required with {L('absorber')} = "
                             f"{out['absorber']!r}")
    te, tp, dt = out["tau_end"], out["tau_permanent"], out["dt"]
    if not te > tp:
        raise ParameterError(f"{L('tau_end')} = {te!r} must be greater than {L('tau_permanent')} = "
                             f"{tp!r} (the permanent regime must not be empty)")
    span = te - tp
    if not math.isfinite(span) or dt > span:
        raise ParameterError(f"{L('dt')} = {dt!r} is out of range; allowed: > 0 and <= "
                             f"{L('tau_end')} - {L('tau_permanent')} = {span:g}")
    n_steps = te / dt
    if not n_steps <= MAX_STEPS:
        raise ParameterError(f"{L('tau_end')} / {L('dt')} = {te!r} / {dt!r} = {n_steps:.3g} RK4 steps; "
                             f"allowed: at most {MAX_STEPS:.0e} (lower {L('tau_end')} or raise {L('dt')})")
    _check_derived(out, label)


def _check_derived(v: dict, label: Callable[[str], str]) -> None:
    """Every derived quantity finite (omega also > 0): extreme but finite inputs can
    overflow or underflow them (``omega0 = 1e-300`` makes omega^2 zero).  Plain
    float arithmetic raises (never warns) on overflow and division by zero."""
    for name in _DERIVED:
        try:
            x = _derive(name, v)
            what = f"is {x!r}"
            bad = not math.isfinite(x) or (name == "omega" and not x > 0)
        except (ZeroDivisionError, OverflowError, ValueError) as exc:
            what, bad = f"cannot be computed ({exc})", True
        if bad:
            formula, deps = _DERIVED[name]
            given = ", ".join(f"{label(d)} = {v[d]!r}" for d in deps)
            raise ParameterError(f"derived {name} = {formula} {what}, not a finite positive "
                                 f"number, at {given}")


def _derive(name: str, v: dict) -> float:
    if name == "a":
        return v["m_r"] / (1.0 + v["m_r"])
    if name == "k":
        return v["m"] * v["omega0"] ** 2
    omega = v["omega0"] / math.sqrt(1.0 + v["m_r"])
    if name == "omega":
        return omega
    omega_f = 2.0 * math.pi * v["St"] * v["U"] / v["D"]
    if name == "omega_f":
        return omega_f
    if name == "Omega":
        return omega_f / omega
    mass = v["m"] * (1.0 + v["m_r"])
    if name == "c_d":
        return v["rho"] * v["D"] * v["C_D"] * v["U"] / (2.0 * mass * omega)
    return v["rho"] * v["C_L0"] * v["U"] ** 2 / (4.0 * mass * omega ** 2)  # c_l


def U_at_Omega(Omega: float, base: Parameters | None = None, m_r: float | None = None) -> float:
    """Flow speed U [m/s] at which the frequency ratio equals ``Omega`` for ``m_r``.

    U = Omega * D * omega0 / (2 pi St sqrt(1 + m_r)).
    """
    base = base or Parameters()
    m_r = base.m_r if m_r is None else m_r
    return Omega * base.D * base.omega0 / (2.0 * math.pi * base.St * math.sqrt(1.0 + m_r))
