"""Compiled building blocks of the batch kernel (``_kernel_template``, ``build``).

Plain numba functions inlined into every generated kernel: the quarter car's accelerations,
the cubic Hermite road, one section of the comfort weighting filter, the running maximum, the
gather of a block's table cells and the kernels' cache-line-aligned arrays. The constants name
the integrators and the flags the kernel counts.
"""

from __future__ import annotations

import llvmlite.ir
import numba
import numpy as np
from numba.core import cgutils, types
from numba.core.imputils import impl_ret_new_ref
from numba.extending import intrinsic
from numba.np.arrayobj import _empty_nd_impl, _parse_shape

EXACT = 0
RK4 = 1

N_COMFORT_SECTIONS = 4
CACHE_LINE = 8  # float64 numbers in a 64-byte cache line
N_FLAGS = 1
FLAG_OUT_OF_RANGE = 0  # samples where the damper left the range of its model (its table)


@numba.njit
def accelerations(x, vx, y, vy, z, vz, damper_force, inv_m1, inv_m2, k1, k2, c2):
    """Body and wheel accelerations [m/s^2] (seed Eqs. 2-5) with the damper force on the body
    ``damper_force`` [N]; inv_m1, inv_m2 are 1/m1, 1/m2 [1/kg]."""
    suspension = k1 * (y - x) + damper_force
    return suspension * inv_m1, (k2 * (z - y) + c2 * (vz - vy) - suspension) * inv_m2


@numba.njit(error_model="numpy")  # no ZeroDivisionError path, which stops a lane loop's vectors
def hermite(z0, v0, z1, v1, theta, dt):
    """Cubic Hermite interpolant [m] and its derivative [m/s] at the fraction theta [-] of the
    step dt [s] from (z0, v0) to (z1, v1) [m, m/s]. The slope terms multiply by 1 / dt, which
    a lane loop computes once, where a division per lane would queue on the shared divider."""
    t2 = theta * theta
    t3 = t2 * theta
    inverse_dt = 1.0 / dt
    z = ((2 * t3 - 3 * t2 + 1) * z0 + (t3 - 2 * t2 + theta) * dt * v0
         + (3 * t2 - 2 * t3) * z1 + (t3 - t2) * dt * v1)
    dz = ((6 * t2 - 6 * theta) * inverse_dt * z0 + (3 * t2 - 4 * theta + 1) * v0
          + (6 * theta - 6 * t2) * inverse_dt * z1 + (3 * t2 - 2 * theta) * v1)
    return z, dz


@numba.njit
def biquad(section, x, s0, s1):
    """One direct-form-II-transposed section (as scipy's sosfilt): (y, new s0, new s1)."""
    b0, b1, b2, a1, a2 = section
    y = b0 * x + s0
    return y, b1 * x - a1 * y + s1, b2 * x - a2 * y


@intrinsic
def running_max(typing_context, value, term):
    """The larger of two floats [their unit], a NaN ignored as ``np.fmax`` ignores it (LLVM's
    ``maxnum``): how a kernel keeps a running maximum. The same result as ``np.fmax``, in
    three vector instructions where numba's ``np.fmax`` takes about twice as many; a plain
    select of the kept value becomes a masked store instead (a peak then cost 2.6 sums)."""
    if not (isinstance(value, types.Float) and isinstance(term, types.Float)):
        return None

    def codegen(context, builder, signature, arguments):
        double = llvmlite.ir.DoubleType()
        maxnum = builder.module.declare_intrinsic(
            "llvm.maxnum", [double], llvmlite.ir.FunctionType(double, [double, double]))
        return builder.call(maxnum, [context.cast(builder, a, t, types.float64) for a, t in
                                     zip(arguments, signature.args)])
    return types.float64(value, term), codegen


@intrinsic
def prefetch(typing_context, array, row, column):
    """Ask the core to bring the cache line of ``array[row, column]`` (a 2-D C-contiguous
    float array; the indices within it) into its caches ahead of a read: LLVM's ``prefetch``,
    which neither faults nor returns anything. The kernels prefetch the per-case roads' next
    samples a chunk ahead of the copy that reads them (``_kernel_template``)."""
    if not (isinstance(array, types.Array) and array.ndim == 2 and array.layout == "C"
            and isinstance(row, types.Integer) and isinstance(column, types.Integer)):
        return None

    def codegen(context, builder, signature, arguments):
        ir = llvmlite.ir
        values = context.make_array(signature.args[0])(context, builder, arguments[0])
        row, column = (context.cast(builder, arguments[k], signature.args[k], types.intp)
                       for k in (1, 2))
        place = builder.add(builder.mul(row, builder.extract_value(values.shape, 1)), column)
        byte, i32 = ir.IntType(8).as_pointer(), ir.IntType(32)
        function = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [byte, i32, i32, i32]),
            "llvm.prefetch.p0")
        builder.call(function, [builder.bitcast(builder.gep(values.data, [place]), byte),
                                ir.Constant(i32, 0), ir.Constant(i32, 3), ir.Constant(i32, 1)])
        return context.get_dummy_value()
    return types.void(array, row, column), codegen


_GATHER_GROUP = 4  # lanes whose cells one group of vector loads and shuffles moves


@intrinsic
def gather_cells(typing_context, workspace, place_row, cell_row, table, first_lane, lanes,
                 width):
    """Copy, for each of the ``lanes`` lanes from ``first_lane`` on (``lanes`` and ``width``
    integer constants, ``first_lane`` any integer; the lanes within the workspace's rows, which
    nothing checks), the ``width`` neighbouring numbers of ``table`` from the flat index (C
    order) in workspace row ``place_row`` into workspace rows ``cell_row`` to
    ``cell_row + width - 1``: the lanes' table cells, gathered between two lane loops of vector
    code (``Damper.cell_width``).

    workspace : 2-D C-contiguous float array (rows, lanes of the block); table : 2-D
    C-contiguous float array; the places are whole numbers as floats, within the table.
    Where ``width`` is 4 (``hydraulics.CELL_WIDTH``), four lanes at a time: each lane's cell
    one vector load, the four transposed by shuffles into one vector store per row, where a
    copy number by number takes a scalar store each (the lanes' lookups in a scalar lane loop
    of their own had cost as much as the rest of the hydraulic table's step;
    docs/engine.md, "Blocks, lanes"). Other widths and the lanes past the last group of four
    are copied one number at a time."""
    literal = (lanes, width)
    if not (all(isinstance(value, types.IntegerLiteral) for value in literal)
            and isinstance(first_lane, types.Integer)
            and all(isinstance(array, types.Array) and array.ndim == 2 and array.layout == "C"
                    and array.dtype == types.float64 for array in (workspace, table))):
        return None
    count, cell_width = (value.literal_value for value in literal)

    def codegen(context, builder, signature, arguments):
        ir = llvmlite.ir
        i32, i64 = ir.IntType(32), ir.IntType(64)
        group = ir.VectorType(ir.DoubleType(), _GATHER_GROUP)
        rows = context.make_array(signature.args[0])(context, builder, arguments[0])
        cells = context.make_array(signature.args[3])(context, builder, arguments[3])
        place, cell, first = (context.cast(builder, arguments[k], signature.args[k],
                                           types.int64) for k in (1, 2, 4))
        lanes_per_row = builder.extract_value(rows.shape, 1)

        def at_row(row, lane, offset=0):  # the address of (row + offset, first + lane)
            row = builder.add(row, ir.Constant(i64, offset))
            column = builder.add(first, ir.Constant(i64, lane))
            return builder.gep(rows.data, [builder.add(builder.mul(row, lanes_per_row),
                                                       column)])

        def vector_at(address):
            return builder.bitcast(address, group.as_pointer())

        lane = 0
        while cell_width == _GATHER_GROUP and lane + _GATHER_GROUP <= count:
            index = builder.fptoui(builder.load(vector_at(at_row(place, lane)), align=8),
                                   ir.VectorType(i64, _GATHER_GROUP))
            v = [builder.load(vector_at(builder.gep(cells.data, [builder.extract_element(
                index, ir.Constant(i32, m))])), align=8) for m in range(_GATHER_GROUP)]
            for j, values in enumerate(_transposed(builder, v)):  # number j of the four cells
                builder.store(values, vector_at(at_row(cell, lane, j)), align=8)
            lane += _GATHER_GROUP
        for lane in range(lane, count):
            index = builder.fptoui(builder.load(at_row(place, lane)), i64)
            for j in range(cell_width):
                number = builder.gep(cells.data, [builder.add(index, ir.Constant(i64, j))])
                builder.store(builder.load(number), at_row(cell, lane, j))
        return context.get_dummy_value()
    return types.void(workspace, place_row, cell_row, table, first_lane, lanes, width), codegen


def _transposed(builder, vectors):
    """The four vectors of four numbers whose number m is number j of ``vectors[m]`` (j = 0 to
    3, in order): a 4 x 4 transpose in eight shuffles."""
    def shuffle(a, b, mask):
        mask_type = llvmlite.ir.VectorType(llvmlite.ir.IntType(32), len(mask))
        return builder.shuffle_vector(a, b, llvmlite.ir.Constant(mask_type, mask))
    v = vectors
    even_01, odd_01 = shuffle(v[0], v[1], [0, 4, 2, 6]), shuffle(v[0], v[1], [1, 5, 3, 7])
    even_23, odd_23 = shuffle(v[2], v[3], [0, 4, 2, 6]), shuffle(v[2], v[3], [1, 5, 3, 7])
    return (shuffle(even_01, even_23, [0, 1, 4, 5]), shuffle(odd_01, odd_23, [0, 1, 4, 5]),
            shuffle(even_01, even_23, [2, 3, 6, 7]), shuffle(odd_01, odd_23, [2, 3, 6, 7]))


@intrinsic
def copy_across(typing_context, destination, row, source, rows, column, lanes):
    """destination[row + j, l] = source[rows[l], column + j] for j = 0 to 3 and each lane l
    below ``lanes`` (an integer constant): four samples of each lane's own row of ``source``
    into four rows of the block's buffer, four lanes at a time (one vector load per lane,
    the shuffles of ``gather_cells``, one vector store per row), the lanes past the last group
    of four one number at a time; where a copy number by number takes a scalar store each
    (the per-case roads' buffer). destination, source : 2-D C-contiguous float arrays;
    rows : 1-D integer array; the columns column to column + 3 within ``source``."""
    if not (isinstance(lanes, types.IntegerLiteral)
            and all(isinstance(array, types.Array) and array.ndim == 2 and array.layout == "C"
                    and array.dtype == types.float64 for array in (destination, source))
            and isinstance(rows, types.Array) and rows.ndim == 1
            and isinstance(rows.dtype, types.Integer)):
        return None
    count = lanes.literal_value

    def codegen(context, builder, signature, arguments):
        ir = llvmlite.ir
        i64 = ir.IntType(64)
        group = ir.VectorType(ir.DoubleType(), _GATHER_GROUP).as_pointer()
        target, values, lane_rows = (context.make_array(signature.args[k])(
            context, builder, arguments[k]) for k in (0, 2, 3))
        first_row, first_column = (context.cast(builder, arguments[k], signature.args[k],
                                                types.int64) for k in (1, 4))
        width, samples = (builder.extract_value(array.shape, 1) for array in (target, values))

        def target_at(lane, j):
            place = builder.add(builder.mul(builder.add(first_row, ir.Constant(i64, j)), width),
                                ir.Constant(i64, lane))
            return builder.gep(target.data, [place])

        def source_at(lane, j=0):
            lane_row = context.cast(builder, builder.load(builder.gep(
                lane_rows.data, [ir.Constant(i64, lane)])), signature.args[3].dtype, types.int64)
            column = builder.add(first_column, ir.Constant(i64, j))
            return builder.gep(values.data, [builder.add(builder.mul(lane_row, samples), column)])

        lane = 0
        while lane + _GATHER_GROUP <= count:
            v = [builder.load(builder.bitcast(source_at(lane + m), group), align=8)
                 for m in range(_GATHER_GROUP)]
            for j, numbers in enumerate(_transposed(builder, v)):
                builder.store(numbers, builder.bitcast(target_at(lane, j), group), align=8)
            lane += _GATHER_GROUP
        for lane in range(lane, count):
            for j in range(_GATHER_GROUP):
                builder.store(builder.load(source_at(lane, j)), target_at(lane, j))
        return context.get_dummy_value()
    return types.void(destination, row, source, rows, column, lanes), codegen


def pad_sections(sos):
    """Weighting sections padded with pass-through sections to the kernel's fixed four."""
    if sos.shape[0] > N_COMFORT_SECTIONS:
        raise ValueError(f"the kernel runs at most {N_COMFORT_SECTIONS} filter sections")
    padded = np.zeros((N_COMFORT_SECTIONS, 6))
    padded[:, 0] = padded[:, 3] = 1.0
    padded[:sos.shape[0]] = sos
    return padded


class _LineAligned:
    """numba's target context, except that the arrays it makes start on a cache line."""

    def __init__(self, context):
        self._context = context

    def __getattr__(self, name):
        return getattr(self._context, name)

    def get_preferred_array_alignment(self, dtype):
        return 8 * CACHE_LINE  # bytes


@intrinsic
def zeros_on_lines(typing_context, shape):
    """``np.zeros(shape)`` (a tuple of ints; float64, C order) whose first number starts a
    64-byte cache line. numba starts the arrays it makes on 32 bytes, so a kernel's workspace
    row of whole lines may start half way through one, and every 8-number vector load and
    store of it then touches two lines: the seed's kernel ran 1.3-1.6x slower with its
    workspace 32 bytes off a line than on one (the same bits), and which of the two a block
    got depended on where the allocator put it."""
    if not (isinstance(shape, types.BaseTuple) and len(shape) > 0
            and all(isinstance(size, types.Integer) for size in shape)):
        return None
    array_type = types.Array(types.float64, len(shape), "C")

    def codegen(context, builder, signature, arguments):
        sizes = _parse_shape(context, builder, signature.args[0], arguments[0])  # as np.zeros:
        # a negative size raises ValueError
        array = _empty_nd_impl(_LineAligned(context), builder, array_type, sizes)
        cgutils.memset(builder, array.data, builder.mul(array.itemsize, array.nitems), 0)
        return impl_ret_new_ref(context, builder, array_type, array._getvalue())
    return array_type(shape), codegen
