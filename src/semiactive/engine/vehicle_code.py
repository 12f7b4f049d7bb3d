"""The generated code of the kernel of a car with several corners (``_vehicle_template``):
each lane's step written out corner by corner and body coordinate by body coordinate, so
that the lane loops hold no inner loop and no array view, and the compiler keeps a lane's
whole state in registers and turns each lane loop into vector instructions (a loop over the
corners inside the lane loop, with a damper table view per corner, stayed scalar).

Names in the generated code: ``p{b}``, ``w{b}`` the body's coordinates and rates; per corner
``y{c}``, ``u{c}`` its wheel's displacement and velocity, ``z{c}`` ... its road over the step,
``q{c}`` its damper vector, ``table{c}`` its damper table; the block's constants ``J{c}_{b}``
(the kinematics), ``S{b}`` (the seat's row) and ``IB{b}`` (1 / mass or inertia) are read
once per block. Every corner's signals and metrics are the quarter car's generated lines,
run with the corner's values bound to the quarter car's names.
"""

from __future__ import annotations

IND = "    "


def _weigh(name, row, sections, signal):
    """Lines passing ``signal`` through the four weighting sections ``sections`` (the names of
    their coefficient tuples) whose 8 states start at workspace row ``row``, into ``name``
    (written out: a function taking the workspace kept the lane loop from vectorising)."""
    lines = []
    for j, section in enumerate(sections):
        source = signal if j == 0 else name
        lines.append(f"{name}, WS[{row} + {2 * j}, l], WS[{row} + {2 * j + 1}, l] = biquad("
                     f"{section}, {source}, WS[{row} + {2 * j}, l], WS[{row} + {2 * j + 1}, l])")
    return lines


COMFORT = ("f0", "f1", "f2", "f3")
ROTATION = ("r0", "r1", "r2", "r3")


def _corner_rows(c):
    return f"CR{c}"


def constants(n_body, n_corners):
    """Lines (at the block's start) binding the block's constants and per-corner tables."""
    lines = []
    for c in range(n_corners):
        lines.append(f"CR{c} = B_END + {c} * STRIDE")
        lines.append(f"table{c} = tables[table_of[case[0], {c}]]")
        for b in range(n_body):
            lines.append(f"J{c}_{b} = kinematics[{c}, {b}]")
    for b in range(n_body):
        lines.append(f"S{b} = seat_row[{b}]")
        lines.append(f"IB{b} = inverse_body[{b}]")
    return lines


def _load(n_body, n_corners):
    """A lane's state, parameters and road at the step's start."""
    lines = []
    for b in range(n_body):
        lines.append(f"p{b} = WS[B_POS + {b}, l]")
        lines.append(f"w{b} = WS[B_VEL + {b}, l]")
    for c in range(n_corners):
        r = _corner_rows(c)
        lines += [f"y{c} = WS[{r} + C_Y, l]", f"u{c} = WS[{r} + C_VY, l]",
                  f"k1_{c} = WS[{r} + C_K1, l]", f"k2_{c} = WS[{r} + C_K2, l]",
                  f"c2_{c} = WS[{r} + C_C2, l]", f"im2_{c} = WS[{r} + C_INV_M2, l]",
                  f"q{c} = _damper_vector(WS, {r}, l)",
                  f"z{c} = WS[{r} + C_Z, l]", f"vz{c} = WS[{r} + C_VZ, l]"]
    return lines


def _stage(n_body, n_corners, s, pos, vel, wheel, wheel_rate, actuator, road, road_rate):
    """Lines of one state derivative (stage ``s``): body accelerations ``ab{b}_{s}``, wheel
    accelerations ``aw{c}_{s}``, and each corner's body point ``x{c}_{s}``, ``vx{c}_{s}``,
    damper force ``fd{c}_{s}`` and suspension force ``F{c}_{s}``; the arguments give the
    names of the state (format strings of the index)."""
    lines = []
    for c in range(n_corners):
        x = " + ".join(f"J{c}_{b} * {pos.format(b)}" for b in range(n_body))
        v = " + ".join(f"J{c}_{b} * {vel.format(b)}" for b in range(n_body))
        y, u = wheel.format(c), wheel_rate.format(c)
        lines += [f"x{c}_{s} = {x}", f"vx{c}_{s} = {v}",
                  f"fd{c}_{s} = damper_force(vx{c}_{s} - {u}, {actuator.format(c)}, q{c}, "
                  f"table{c})",
                  f"F{c}_{s} = k1_{c} * ({y} - x{c}_{s}) + fd{c}_{s}",
                  f"aw{c}_{s} = (k2_{c} * ({road.format(c)} - {y}) + c2_{c} * "
                  f"({road_rate.format(c)} - {u}) - F{c}_{s}) * im2_{c}"]
    for b in range(n_body):
        force = " + ".join(f"J{c}_{b} * F{c}_{s}" for c in range(n_corners))
        lines.append(f"ab{b}_{s} = ({force}) * IB{b}")
    return lines


def _point_acceleration(n_body, c, s):
    return " + ".join(f"J{c}_{b} * ab{b}_{s}" for b in range(n_body))


def _actuators(n_corners, held_known=False):
    """The acting demand (the delayed one, or ``now{c}``, the one held now: read here unless
    ``held_known``), its target and the actuator over the step, per corner."""
    lines = []
    for c in range(n_corners):
        r = _corner_rows(c)
        if not held_known:
            lines.append(f"now{c} = WS[{r} + C_HELD, l]")
        # both values loaded, one selected: a conditional load does not vectorise
        lines += [f"delayed{c} = WS[{r} + C_DEMAND, l]",
                  f"dem{c} = delayed{c} if delayed else now{c}",
                  f"tgt{c} = damper_target(dem{c}, q{c})",
                  f"lagging{c} = WS[{r} + C_ACTUATOR, l]",
                  f"act{c} = tgt{c} if (WS[{r} + C_TAU, l] == 0.0 or first) else lagging{c}"]
    return lines


def _law(n_body, n_corners):
    """Each corner's law on its measurements at the step's start (the accelerations with the
    actuators as they are before this sample's demands act, for a law that reads them):
    lines leaving the demand held after this sample in ``fresh{c}``."""
    body = [f"act{c} = WS[{_corner_rows(c)} + C_ACTUATOR, l]" for c in range(n_corners)]
    body.append("if LAW_READS_ACCELERATION:")
    body += [IND + line for line in _stage(n_body, n_corners, 0, "p{}", "w{}", "y{}", "u{}",
                                           "act{}", "z{}", "vz{}")]
    body += [IND + f"ax{c} = {_point_acceleration(n_body, c, 0)}" for c in range(n_corners)]
    body += [IND + f"ay{c} = aw{c}_0" for c in range(n_corners)]
    body.append("else:")
    for c in range(n_corners):
        body += [IND + f"x{c}_0 = " + " + ".join(f"J{c}_{b} * p{b}" for b in range(n_body)),
                 IND + f"vx{c}_0 = " + " + ".join(f"J{c}_{b} * w{b}" for b in range(n_body)),
                 IND + f"ax{c} = 0.0", IND + f"ay{c} = 0.0"]
    rates = ", ".join(f"w{b}" if b < n_body else "0.0" for b in range(3))
    for c in range(n_corners):
        r = _corner_rows(c)
        body += [f"m = exact_measure(x{c}_0, vx{c}_0, y{c}, u{c}, z{c}, ax{c}, ay{c}, "
                 f"WS[{r} + C_SOFT, l], WS[{r} + C_FIRM, l], {rates}, WS[{r} + C_PREVIEW, l], "
                 f"WS[{r} + C_PREVIEW_AVAILABLE, l])",
                 f"fresh{c} = _control(m, _parameters(WS, {r}, l), WS[{r} + C_HELD, l], "
                 f"WS[{r} + C_HYSTERESIS, l], WS[{r} + C_MAX_CHANGE, l], first)"]
    return body


def control(n_body, n_corners):
    """The lane loop of a control sample run apart from the step (when histories are kept or
    the law runs less often than every step): each corner's law (``_law``) into its held
    demand."""
    body = _load(n_body, n_corners) + _law(n_body, n_corners)
    body += [f"WS[{_corner_rows(c)} + C_HELD, l] = fresh{c}" for c in range(n_corners)]
    return ["for l in range(BLOCK):"] + [IND + line for line in body]


def _bind(c, s):
    """The quarter car's names bound to corner ``c``'s values at stage ``s``."""
    return [f"x, vx, ax = x{c}_{s}, vx{c}_{s}, ax{c}", f"y, vy, ay = y{c}, u{c}, aw{c}_{s}",
            f"z, vz = z{c}, vz{c}", f"k1, k2, c2 = k1_{c}, k2_{c}, c2_{c}",
            f"q, table = q{c}, table{c}", f"demand, actuator = dem{c}, act{c}",
            "v = vx - vy", f"fd = fd{c}_{s}"]


def record(n_body, n_corners, signal_lines):
    """The body of ``_record`` (one lane ``l``, case ``i``): every corner's kept signals (the
    quarter car's generated ``signal_lines``, for corner ``c``) and the body's histories."""
    lines = _load(n_body, n_corners) + _actuators(n_corners)
    lines += _stage(n_body, n_corners, 1, "p{}", "w{}", "y{}", "u{}", "act{}", "z{}", "vz{}")
    for c in range(n_corners):
        r = _corner_rows(c)
        lines.append(f"ax{c} = {_point_acceleration(n_body, c, 1)}")
        lines += _bind(c, 1)
        lines += ["jerk = 0.0 if first else jerk_sample(ax, "
                  f"WS[{r} + C_PREVIOUS_KEPT, l], 1.0 / dt)",
                  f"WS[{r} + C_PREVIOUS_KEPT, l] = ax",
                  "opening = actuator if ACTUATOR_IS_OPENING else 0.0",
                  "c = damper_coefficient(v, actuator, q, table)",
                  "for j in range(keep.shape[0]):"]
        lines += [IND + line.replace("histories[j, i, k]", f"histories[j, i, {c}, k]")
                  for line in signal_lines]
    for b in range(n_body):
        lines += [f"body_histories[{3 * b}, i, k] = p{b}",
                  f"body_histories[{3 * b + 1}, i, k] = w{b}",
                  f"body_histories[{3 * b + 2}, i, k] = ab{b}_1"]
    seat = " + ".join(f"S{b} * ab{b}_1" for b in range(n_body))
    lines.append(f"body_histories[{3 * n_body}, i, k] = {seat}")
    return lines


def step(n_body, n_corners, accumulate_lines):
    """The lane loop of one step: the law (in every lane at every step, kept where this step
    is a control sample the loop serves, ``law_in_loop``: a select, not a jump, as in the
    quarter car's kernel), the actuators, the sample's metrics (the quarter car's generated
    ``accumulate_lines`` for every corner; the body's comfort) and the RK4 step."""
    lines = _load(n_body, n_corners) + _law(n_body, n_corners)
    for c in range(n_corners):
        r = _corner_rows(c)
        lines += [f"kept{c} = WS[{r} + C_HELD, l]",
                  f"now{c} = fresh{c} if law_in_loop else kept{c}",
                  f"WS[{r} + C_HELD, l] = now{c}"]
    lines += _actuators(n_corners, held_known=True)
    for c in range(n_corners):
        r = _corner_rows(c)
        lines += [f"decay{c} = WS[{r} + C_DECAY_HALF, l]",
                  f"mid{c} = tgt{c} + (act{c} - tgt{c}) * decay{c}",
                  f"end{c} = tgt{c} + (act{c} - tgt{c}) * decay{c} * decay{c}",
                  f"za{c}, va{c} = WS[{r} + C_Z1, l], WS[{r} + C_V1, l]",
                  f"zm{c}, vm{c} = WS[{r} + C_ZM, l], WS[{r} + C_VZM, l]"]
    lines += _stage(n_body, n_corners, 1, "p{}", "w{}", "y{}", "u{}", "act{}", "z{}", "vz{}")
    for c in range(n_corners):
        r = _corner_rows(c)
        lines += [f"ax{c} = {_point_acceleration(n_body, c, 1)}",
                  "if DAMPER_HAS_RANGE:",
                  IND + f"WS[{r} + C_OUT, l] += 1.0 if damper_out_of_range(vx{c}_1 - u{c}, "
                        f"q{c}) else 0.0"]
        lines += _bind(c, 1)
        lines += ["if TRACK_JERK:",
                  IND + "jerk = 0.0 if first else jerk_sample(ax, "
                        f"WS[{r} + C_PREVIOUS, l], 1.0 / dt)",
                  IND + f"WS[{r} + C_PREVIOUS, l] = ax",
                  "if WEIGHTED:",
                  *[IND + line for line in _weigh("weighted", f"{r} + C_WEIGHTING", COMFORT,
                                                  "ax")],
                  f"static_load_l = WS[{r} + C_STATIC, l]"]
        lines += [line.replace("R_ACC", f"{r} + C_ACC") for line in accumulate_lines]
    seat = " + ".join(f"S{b} * ab{b}_1" for b in range(n_body))
    roll = "ab2_1" if n_body > 2 else "0.0"
    lines += [f"seat = {seat}", "pitch = ab1_1", f"roll = {roll}",
              "WS[B_SUMS, l] += seat * seat",
              "WS[B_SUMS + 1, l] = running_max(WS[B_SUMS + 1, l], abs(seat))",
              "WS[B_SUMS + 2, l] += pitch * pitch",
              "WS[B_SUMS + 3, l] += roll * roll",
              *_weigh("weighted_seat", "B_FILTERS", COMFORT, "seat"),
              "WS[B_SUMS + 4, l] += weighted_seat * weighted_seat",
              "WS[B_SUMS + 5, l] += (weighted_seat * weighted_seat) * (weighted_seat * "
              "weighted_seat)",
              *_weigh("weighted_pitch", "B_FILTERS + 8", ROTATION, "pitch"),
              "WS[B_SUMS + 6, l] += weighted_pitch * weighted_pitch"]
    if n_body > 2:
        lines += [*_weigh("weighted_roll", "B_FILTERS + 16", ROTATION, "roll"),
                  "WS[B_SUMS + 7, l] += weighted_roll * weighted_roll"]
    # RK4, in the quarter car's form: x + dt (v + dt (a1 + a2 + a3) / 6)
    stages = (("h", "mid{}", "zm{}", "vm{}"), ("h", "mid{}", "zm{}", "vm{}"),
              ("dt", "end{}", "za{}", "va{}"))
    for s, (span, actuator, road, road_rate) in enumerate(stages, start=2):
        previous = s - 1
        for b in range(n_body):
            lines += [f"p{b}_{s} = p{b} + {span} * " + (f"w{b}" if s == 2 else f"w{b}_{previous}"),
                      f"w{b}_{s} = w{b} + {span} * ab{b}_{previous}"]
        for c in range(n_corners):
            lines += [f"y{c}_{s} = y{c} + {span} * " + (f"u{c}" if s == 2 else f"u{c}_{previous}"),
                      f"u{c}_{s} = u{c} + {span} * aw{c}_{previous}"]
        lines += _stage(n_body, n_corners, s, f"p{{}}_{s}", f"w{{}}_{s}", f"y{{}}_{s}",
                        f"u{{}}_{s}", actuator, road, road_rate)
    for b in range(n_body):
        lines += [f"WS[B_POS + {b}, l] = p{b} + dt * (w{b} + dt * (ab{b}_1 + ab{b}_2 + ab{b}_3)"
                  " / 6.0)",
                  f"WS[B_VEL + {b}, l] = w{b} + dt * (ab{b}_1 + 2 * ab{b}_2 + 2 * ab{b}_3 + "
                  f"ab{b}_4) / 6.0"]
    for c in range(n_corners):
        r = _corner_rows(c)
        lines += [f"WS[{r} + C_Y, l] = y{c} + dt * (u{c} + dt * (aw{c}_1 + aw{c}_2 + aw{c}_3)"
                  " / 6.0)",
                  f"WS[{r} + C_VY, l] = u{c} + dt * (aw{c}_1 + 2 * aw{c}_2 + 2 * aw{c}_3 + "
                  f"aw{c}_4) / 6.0",
                  f"WS[{r} + C_ACTUATOR, l] = end{c}"]
    return ["for l in range(BLOCK):"] + [IND + line for line in lines]
