"""Command line: `semiactive paper --out DIR` and `semiactive compare --out DIR`."""

from __future__ import annotations

import argparse
import pathlib
import sys

from . import __version__
from .exceptions import ParameterError


def _paper(args) -> int:
    from .report.paper import write_paper
    from .studies.goszczak2020 import SeedSettings
    from .studies.hydraulic_seed import HydraulicSettings
    from .studies.ride import RideSettings

    settings = SeedSettings(c_min=args.c_min, dt=args.dt)
    hydraulic = HydraulicSettings(valve_time_constant=args.valve_time)
    ride = RideSettings(profile=args.profile, profile_speed=args.profile_speed / 3.6)
    output = write_paper(args.out, settings, hydraulic, ride)
    verdict = output["metrics"]["claim"]
    figures = len(list(pathlib.Path(args.out).glob("*.png")))
    print(f"wrote {args.out}/report.html, metrics.json and {figures} figures")
    print(f"seed claim (>20 % lower peak body acceleration) holds for the whole record: "
          f"{verdict['holds_for_whole_record']} "
          f"({verdict['whole_record_change_percent']:+.1f} %); holds in bands: "
          f"{', '.join(verdict['bands_where_it_holds']) or 'none'}")
    return 0


def _number_list(option, text, unit):
    """A comma-separated list of positive numbers from the command line [unit]."""
    try:
        values = tuple(float(x) for x in str(text).split(",") if x.strip())
    except ValueError:
        values = ()
    if not values or any(not v > 0 or v != v or v == float("inf") for v in values):
        raise ParameterError(f"compare: `{option}`={text!r} must be a comma-separated list of "
                             f"positive numbers [{unit}], e.g. 30,60,90,120")
    return values


def _compare(args) -> int:
    from .parameter_sets import parameter_sets
    from .report.compare_section import write_report
    from .studies.compare import CompareSettings, run_study
    from .studies.compare_hysteresis import HysteresisSettings

    cars = tuple(x.strip() for x in args.cars.split(",") if x.strip())
    known = list(parameter_sets())
    for car in cars or ("",):
        if car not in known:
            raise ParameterError(f"compare: `--cars` names {car!r}, not a parameter set; "
                                 f"choose from {', '.join(known)} (comma-separated)")
    for option, value in (("--seeds", args.seeds),):
        if value < 1:
            raise ParameterError(f"compare: `{option}`={value} must be an integer >= 1")
    for option, value in (("--duration", args.duration), ("--dt", args.dt),
                          ("--soft-ratio", args.soft_ratio), ("--firm-ratio", args.firm_ratio)):
        if not value > 0 or value == float("inf"):
            raise ParameterError(f"compare: `{option}`={value} must be a positive number")
    speeds = _number_list("--speeds", args.speeds, "km/h")
    hysteresis = HysteresisSettings(reference=not args.no_reference)
    try:
        settings = CompareSettings(cars=cars, seeds=args.seeds, duration=args.duration,
                                   dt=args.dt, speeds=tuple(v / 3.6 for v in speeds),
                                   soft_ratio=args.soft_ratio, firm_ratio=args.firm_ratio,
                                   hysteresis=hysteresis)
    except ParameterError as error:  # name the option, not the settings field
        message = str(error).replace("CompareSettings: ", "compare: ")
        for field in ("soft_ratio", "firm_ratio", "dt", "duration", "seeds", "speeds"):
            message = message.replace(f"`{field}`", f"`--{field.replace('_', '-')}`")
        raise ParameterError(message) from None
    study = run_study(settings)
    timing = None
    if not args.no_timing:
        from .studies.control_timing import run_timing_study
        timing = run_timing_study()
    metrics = write_report(args.out, study, timing)
    h = metrics["hysteresis"]
    figures = len(list(pathlib.Path(args.out).glob("compare_*.png")))
    print(f"wrote {args.out}/report.html, metrics.json and {figures} figures "
          f"({study.elapsed:.0f} s)")
    for finding in study.table.findings():
        if finding.group == "iso" and finding.metric in ("a_w", "tyre_load_ratio"):
            low, high = finding.change
            print(f"{finding.car}, ISO roads, best {finding.metric}: {finding.law} "
                  f"({low:+.1f} to {high:+.1f} %)")
    span = h["continuous_time_range"]
    print(f"seed law near 7.45-7.5 Hz: two periodic solutions: {h['coexisting']}"
          + (f" (both at {span[0]:.2f}-{span[1]:.2f} Hz with continuous-time switching)"
             if span else ""))
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="semiactive", description=__doc__)
    parser.add_argument("--version", action="version", version=f"semiactive {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    paper = commands.add_parser("paper", help="reproduce the seed study into a folder")
    paper.add_argument("--out", default="results/paper", help="output folder")
    paper.add_argument("--c-min", type=float, default=22.0,
                       help="soft damping of the semi-active damper, the seed's 'almost zero' "
                            "[N s/m] (default 22 = 1 %% of 2200)")
    paper.add_argument("--dt", type=float, default=5e-4, help="simulation step [s]")
    paper.add_argument("--valve-time", type=float, default=0.005,
                       help="switching time constant of the hydraulic bypass valve [s] "
                            "(default 0.005; 0 = ideal valve)")
    paper.add_argument("--profile", default=None,
                       help="measured road profile to drive: CSV with 'distance [m], height "
                            "[mm]' columns (units in the header), or an OpenCRG .crg file")
    paper.add_argument("--profile-speed", type=float, default=60.0,
                       help="speed over the measured profile [km/h] (default 60)")
    paper.set_defaults(run=_paper)
    comp = commands.add_parser("compare", help="compare every control law of the library "
                               "against passive on the chirp, step, bump and ISO roads")
    comp.add_argument("--out", default="results/compare", help="output folder")
    comp.add_argument("--cars", default="goszczak2020,megane",
                      help="parameter sets, comma-separated (default goszczak2020,megane)")
    comp.add_argument("--speeds", default="30,60,90,120",
                      help="ISO road speeds [km/h], comma-separated (default 30,60,90,120)")
    comp.add_argument("--seeds", type=int, default=4,
                      help="ISO road realisations per speed (default 4)")
    comp.add_argument("--duration", type=float, default=100.0,
                      help="simulated time per ISO road run [s] (default 100)")
    comp.add_argument("--dt", type=float, default=1e-3,
                      help="simulation step of the road runs [s] (default 0.001)")
    comp.add_argument("--soft-ratio", type=float, default=0.25,
                      help="c_min of the semi-active damper / passive coefficient (default "
                           "0.25)")
    comp.add_argument("--firm-ratio", type=float, default=2.0,
                      help="c_max / passive coefficient (default 2)")
    comp.add_argument("--no-reference", action="store_true",
                      help="skip the reference-solver checks of the 7.45 Hz study (faster, "
                           "no continuous-time verdict)")
    comp.add_argument("--no-timing", action="store_true",
                      help="leave out the control-timing study (sensing, controller period "
                           "and delay, neutral position, jerk-free switching; about 30 s)")
    comp.set_defaults(run=_compare)
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except ParameterError as error:
        print(f"semiactive: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
