"""Units of a run's quantities and the one SI <-> imperial conversion of the package.

Every run file gives its quantities in SI (or in the user model's own units, which are left as
they are). A figure shown in "imperial" units converts speeds to ft/s, lengths to ft and so on,
through `convert` only.

>>> convert(1.0, "m/s", "imperial")
(3.280839895013123, 'ft/s')
"""
import numpy as np

FT = 0.3048  # m per ft (exact)
LBF = 4.4482216152605  # N per lbf (exact)
SLUG = LBF / FT  # kg per slug (1 lbf s^2 / ft)

SYSTEMS = ("si", "imperial")

# SI unit -> (imperial unit, factor: imperial value = factor * SI value)
IMPERIAL = {
    "m/s": ("ft/s", 1.0 / FT),
    "m": ("ft", 1.0 / FT),
    "m^2": ("ft^2", 1.0 / FT ** 2),
    "kg": ("slug", 1.0 / SLUG),
    "kg/m^3": ("slug/ft^3", FT ** 3 / SLUG),
    "kg/m": ("slug/ft", FT / SLUG),
    "N": ("lbf", 1.0 / LBF),
    "N/m": ("lbf/ft", FT / LBF),
    "N m": ("lbf ft", 1.0 / (LBF * FT)),
    "N m^2": ("lbf ft^2", 1.0 / (LBF * FT ** 2)),
    "Pa": ("psf", FT ** 2 / LBF),
}


def check_system(system):
    if system not in SYSTEMS:
        raise ValueError(f"units must be one of {', '.join(SYSTEMS)}, got {system!r}")
    return system


def factor(unit, system):
    """(factor, shown unit) for a quantity in `unit` (SI) shown in `system` ("si" or "imperial")."""
    check_system(system)
    if system == "imperial" and unit in IMPERIAL:
        shown, f = IMPERIAL[unit]
        return f, shown
    return 1.0, unit


def convert(value, unit, system):
    """(value in `system`, its unit) for `value` given in the SI `unit`; arrays and Series too."""
    f, shown = factor(unit, system)
    if f == 1.0:
        return value, shown
    if isinstance(value, (list, tuple)):
        value = np.asarray(value, dtype=float)
    return value * f, shown


def axis_label(name, unit):
    """'V [ft/s]', or just the name for a dimensionless quantity ('-' or no unit)."""
    return f"{name} [{unit}]" if unit and unit != "-" else name
