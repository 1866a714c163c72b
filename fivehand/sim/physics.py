"""The physics settings of the hold test's MuJoCo scene, stated once.

They follow the MuJoCo evaluation of DexGraspBench / BODex
(JYChen18/DexGraspBench, ``src/util/hand_util.py``): implicit-fast
integration, elliptic friction cones, impratio 10, two no-slip iterations,
stiff contacts (solref 5 ms critically damped, solimp 0.5 / 0.99 / 0.1 mm)
and gravity off, the load being a force on the object. Where fivehand's model
differs the value is fivehand's, and the reason is given:

* ``timestep`` 2 ms, the hand export's step (DexGraspBench: 4 ms): the servo
  armature of :mod:`fivehand.hand.actuators` is sized for it;
* ``condim`` 3, point contact with Coulomb friction: the contact model the
  synthesiser verifies (``pcwf``), so that the simulation adds no torsional
  friction the analysis did not count on (DexGraspBench: 4);
* multi-point convex collisions (``multiccd``) on, so that a face pressed on a
  face (a prism on the palm) touches at several points and resists a torque,
  as it does in the synthesiser's palm patches.

docs/hold-test.md tabulates them with their sources.
"""

from __future__ import annotations

from dataclasses import dataclass

from .._util.errors import InvalidParameter
from .._util.validation import number_in_range

#: Allowed integration step [s] (MuJoCo needs solref's time constant >= 2 steps).
TIMESTEP_RANGE = (1e-4, 0.004)


@dataclass(frozen=True)
class PhysicsSettings:
    """MuJoCo options of the hold-test scene (see the module doc).

    Attributes:
        timestep: Integration step [s], in :data:`TIMESTEP_RANGE` and at most solref[0] / 2.
        impratio: Ratio of frictional to normal constraint impedance (elliptic cones).
        noslip_iterations: No-slip solver iterations after the main solver.
        condim: Contact dimensionality of every hand-object contact: 1 (frictionless),
            3 (sliding friction) or 4 (plus torsional friction).
        torsional_friction: Torsional friction coefficient [m], used only with condim 4.
        solref: Contact (time constant [s], damping ratio).
        solimp: Contact impedance (d0, d_width, width [m]).
        multiccd: Several contact points between two convex geoms.
    """

    timestep: float = 0.002
    impratio: float = 10.0
    noslip_iterations: int = 2
    condim: int = 3
    torsional_friction: float = 0.02
    solref: tuple[float, float] = (0.005, 1.0)
    solimp: tuple[float, float, float] = (0.5, 0.99, 1e-4)
    multiccd: bool = True

    #: Not settable: what the scene always uses.
    integrator = "implicitfast"
    cone = "elliptic"

    def __post_init__(self) -> None:
        number_in_range("timestep", self.timestep, *TIMESTEP_RANGE, "s")
        number_in_range("impratio", self.impratio, 1.0, 1e3)
        if (
            isinstance(self.noslip_iterations, bool)
            or not isinstance(self.noslip_iterations, int)
            or not 0 <= self.noslip_iterations <= 100
        ):
            raise InvalidParameter("noslip_iterations", self.noslip_iterations, "an integer in [0, 100]")
        if self.condim not in (1, 3, 4):
            raise InvalidParameter("condim", self.condim, "1, 3 or 4")
        number_in_range("torsional_friction", self.torsional_friction, 0.0, 1.0, "m")
        if len(self.solref) != 2:
            raise InvalidParameter("solref", self.solref, "(time constant [s], damping ratio)")
        number_in_range(
            "solref[0]", self.solref[0], 2 * self.timestep, 1.0, "s", hint="MuJoCo needs at least two steps"
        )
        number_in_range("solref[1]", self.solref[1], 0.1, 10.0)
        if len(self.solimp) != 3:
            raise InvalidParameter("solimp", self.solimp, "(d0, d_width, width [m])")
        number_in_range("solimp[0]", self.solimp[0], 0.0, 1.0)
        number_in_range("solimp[1]", self.solimp[1], self.solimp[0], 1.0)
        number_in_range("solimp[2]", self.solimp[2], 0.0, 0.1, "m", lo_open=True)
        if not isinstance(self.multiccd, bool):
            raise InvalidParameter("multiccd", self.multiccd, "True or False")

    @classmethod
    def dexgraspbench(cls) -> PhysicsSettings:
        """DexGraspBench's contact dimensionality: condim 4, sliding plus torsional friction.

        Torsional friction :attr:`torsional_friction` 0.02 m; the rest as fivehand's (module doc).
        """
        return cls(condim=4)

    def friction(self, mu: float) -> str:
        """MJCF ``friction`` of a contact with sliding friction ``mu``."""
        torsion = self.torsional_friction if self.condim >= 4 else 0.0
        return f"{_num(mu)} {_num(torsion)} 0"

    def as_dict(self) -> dict:
        """Every setting, for reports and documents."""
        return {
            "timestep": self.timestep,
            "integrator": self.integrator,
            "cone": self.cone,
            "impratio": self.impratio,
            "noslip_iterations": self.noslip_iterations,
            "condim": self.condim,
            "torsional_friction": self.torsional_friction if self.condim >= 4 else 0.0,
            "solref": list(self.solref),
            "solimp": list(self.solimp),
            "multiccd": self.multiccd,
            "gravity": [0.0, 0.0, 0.0],
        }


def _num(x: float) -> str:
    x = float(x)
    return "0" if x == 0.0 else repr(x)
