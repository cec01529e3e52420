# Type stubs of the compiled core magadcs._core (python/src/*.cpp). Use the package's modules
# (magadcs.field, magadcs.orbit, magadcs.attitude, magadcs.scenario, magadcs.design): they
# document units and broadcast; these are their building blocks.
from typing import Any, Dict, List, Tuple

import numpy as np

__version__: str

class Error(Exception): ...

class LoadedScenario:
    @staticmethod
    def from_yaml(text: str, source: str = ..., base_dir: str = ...) -> LoadedScenario: ...
    @staticmethod
    def from_file(path: str) -> LoadedScenario: ...
    name: str
    source: str
    epoch: field.Epoch
    controller: str
    duration_s: float
    output_step_s: float
    r0_eci_m: np.ndarray
    v0_eci_mps: np.ndarray
    q_bo0: np.ndarray
    inertia_kgm2: np.ndarray
    def copy(self) -> LoadedScenario: ...

def simulate(scenario: LoadedScenario, model: str = ...) -> Tuple[str, List[str], np.ndarray]: ...
def design(scenario: LoadedScenario, floquet_orbits: int = ...) -> Tuple[str, Dict[str, Any]]: ...
def floquet(scenario: LoadedScenario, orbits: int = ..., method: str = ...) -> Tuple[str, Dict[str, Any]]: ...
def optimize(scenario: LoadedScenario, method: str = ..., max_evaluations: int = ..., orbits: int = ...,
             peak_moment_limit_Am2: float = ..., constraint_orbits: int = ..., gains: str = ...) -> str: ...
def robustness(scenario: LoadedScenario, resolution_deg: float = ..., min_angle_deg: float = ...,
               max_angle_deg: float = ..., threshold_deg: float = ..., threads: int = ...,
               scenario_rate: bool = ...) -> str: ...

class field:
    class Epoch:
        def __init__(self) -> None: ...
        @staticmethod
        def parse(iso: str) -> field.Epoch: ...
        @staticmethod
        def from_utc(year: int, month: int, day: int, hour: int = ..., minute: int = ...,
                     seconds: float = ...) -> field.Epoch: ...
        @staticmethod
        def from_decimal_year(year: float) -> field.Epoch: ...
        @staticmethod
        def from_julian_date_utc(jd1: float, jd2: float = ...) -> field.Epoch: ...
        def plus_seconds(self, seconds: float) -> field.Epoch: ...
        julian_date_utc: float
        modified_julian_date_utc: float
        julian_date_tt: float
        decimal_year: float
        def iso(self) -> str: ...
        def gmst_rad(self, dut1_s: float = ...) -> float: ...
        def gmst82_rad(self, dut1_s: float = ...) -> float: ...

    class FieldModel:
        def __init__(self, name_or_path: str) -> None: ...
        name: str
        source: str
        degree: int
        valid_from_year: float
        valid_to_year: float
        reference_radius_m: float
        max_radius_m: float
        def covers_year(self, year: float) -> bool: ...
        def ecef(self, r_ecef_m: np.ndarray, year: np.ndarray, degree: int = ..., extrapolate: bool = ...) -> np.ndarray: ...
        def eci(self, r_eci_m: np.ndarray, year: np.ndarray, theta_g_rad: np.ndarray, degree: int = ...,
                extrapolate: bool = ...) -> np.ndarray: ...
        def ned(self, lat_deg: np.ndarray, lon_deg: np.ndarray, alt_m: np.ndarray, year: np.ndarray, degree: int = ...,
                extrapolate: bool = ..., ellipsoid: str = ...) -> np.ndarray: ...
        def spherical(self, r_m: np.ndarray, colat_deg: np.ndarray, lon_deg: np.ndarray, year: np.ndarray,
                      degree: int = ..., extrapolate: bool = ...) -> np.ndarray: ...

    @staticmethod
    def builtin_models() -> List[Dict[str, Any]]: ...
    @staticmethod
    def default_model_name(year: float) -> str: ...
    @staticmethod
    def geodetic_to_ecef(lat_deg: np.ndarray, lon_deg: np.ndarray, alt_m: np.ndarray, ellipsoid: str = ...) -> np.ndarray: ...
    @staticmethod
    def ecef_to_eci(v_ecef: np.ndarray, theta_g_rad: np.ndarray) -> np.ndarray: ...
    @staticmethod
    def eci_to_ecef(v_eci: np.ndarray, theta_g_rad: np.ndarray) -> np.ndarray: ...

class orbit:
    MU_EARTH_M3PS2: float
    EARTH_EQUATORIAL_RADIUS_M: float
    J2: float

    class Elements:
        def __init__(self, a_m: float, e: float, i_rad: float, raan_rad: float = ..., argp_rad: float = ...,
                     nu_rad: float = ...) -> None: ...
        a_m: float
        e: float
        i_rad: float
        raan_rad: float
        argp_rad: float
        nu_rad: float
        def validate(self) -> None: ...

    class KeplerOrbit:
        def __init__(self, elements: orbit.Elements, mu: float = ...) -> None: ...
        def states(self, t_s: np.ndarray) -> Tuple[np.ndarray, np.ndarray]: ...
        def true_anomaly(self, t_s: np.ndarray) -> np.ndarray: ...
        period_s: float
        mean_motion_radps: float
        mu: float
        elements: orbit.Elements

    class Tle:
        name: str
        catalog_number: int
        classification: str
        international_designator: str
        epoch_year: int
        epoch_day: float
        epoch: field.Epoch
        ndot_over_2_radps2: float
        nddot_over_6_radps3: float
        bstar_per_er: float
        ephemeris_type: int
        element_set_number: int
        inclination_rad: float
        raan_rad: float
        eccentricity: float
        arg_perigee_rad: float
        mean_anomaly_rad: float
        mean_motion_radps: float
        revolution_number: int

    class Sgp4:
        def __init__(self, tle: orbit.Tle, gravity: str = ..., opsmode: str = ...) -> None: ...
        def propagate(self, tsince_min: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]: ...
        def minutes_since_epoch(self, t: field.Epoch) -> float: ...
        deep_space: bool
        epoch: field.Epoch
        tle: orbit.Tle

class attitude: ...
