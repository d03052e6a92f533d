"""Wall loads of glass beads in a conical hopper under a circular bin, and the same in a wedge under a plane bin.

Run: python examples/wall_loads.py [chart.png]
Prints the radial-field wall stress coefficient, the slice-method exponent, Janssen's bin pressure, the switch
stress at the transition and the filling load (EN 1991-4's F_f) at the outlet beside the discharge one, and writes
the wall-stress chart of the cone.
"""
import sys

from hopper import defaults
from hopper.charts.output import save_figure
from hopper.charts.walls import wall_stress_figure
from hopper.stress.walls import wall_loads

#: the built-in default case: glass beads (hopper.defaults, with the sources of each number)
GLASS_BEADS = dict(phi=defaults.PHI, phi_w=defaults.PHI_W, half_angle=defaults.HALF_ANGLE)


def main(chart: str = "wall_loads.png") -> None:
    for geometry in ("cone", "wedge"):
        loads = wall_loads(**GLASS_BEADS, geometry=geometry, outlet_m=0.03, bin_width_m=defaults.BIN_WIDTH,
                           bin_height_m=defaults.BIN_HEIGHT, density_kg_m3=defaults.BULK_DENSITY, rows=101)
        print(f"{geometry}: N_w = {loads.wall_normal_coefficient:.5f}; "
              f"passive F = {loads.passive_slice.wall_ratio:.4f} "
              f"(n = {loads.passive_slice.exponent:.4f}); radial-field F = {loads.radial_slice.wall_ratio:.4f} "
              f"(n = {loads.radial_slice.exponent:.4f}); K = {loads.janssen.lateral_ratio:.4f}; "
              f"bin wall pressure at the transition {loads.bin_wall_normal_at_transition_kpa:.3f} kPa; "
              f"switch stress {loads.switch_stress_kpa:.3f} kPa "
              f"(radial-field F: {loads.switch_stress_radial_kpa:.3f}); "
              f"at the outlet filling {loads.filling_wall_normal_kpa[0]:.3f} kPa (F_f = "
              f"{loads.filling_slice.wall_ratio:.4f}), discharge slice {loads.slice_wall_normal_kpa[0]:.3f} kPa")
        if geometry == "cone":
            save_figure(wall_stress_figure(loads), chart)
    print(f"wrote {chart}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
