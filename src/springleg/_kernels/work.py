"""Rows of the stance work array ``W`` (shape (N_WORK, N_STANCE)) shared by the methods.

Every stance vector, stage, guard vector and dense-output coefficient of a stance lives in a
row of this one array, and the kernels that fill or read them take ``W`` and row numbers
(``flow(..., W, iy, io)`` reads the state in row ``iy`` and writes its derivative to row
``io``).  Compiled, a row taken as an array of its own (``W[i]``) would be a new view, with
an atomic reference count on every step; indexing ``W[i, j]`` costs nothing of the kind.
"""

from springleg._kernels.layout import N_GUARDS, N_STANCE

Y = 0  # state at the step's start
F = 1  # its derivative (first same as last)
YN = 2  # state at the step's end
FN = 3
YE = 4  # two rows: error estimates (DP5 uses the first; DOP853 its 5th- and 3rd-order ones)
YT = 6  # trial state of the event locator
FT = 7
K0 = 8  # stages: 16 rows (DOP853 with its three dense-output stages; DP5 uses 6)
N_STAGES = 16
D0 = K0 + N_STAGES  # 7 rows: DOP853's dense-output coefficients
N_DENSE_COEF = 7
# guards (columns layout.G_*) and their time derivatives along the flow
GUARD0 = D0 + N_DENSE_COEF  # at the step's start
RATE0 = GUARD0 + 1
GUARD1 = GUARD0 + 2  # at its end
RATE1 = GUARD0 + 3
GUARD_T = GUARD0 + 4  # at the event locator's trial
RATE_T = GUARD0 + 5
N_WORK = GUARD0 + 6

assert N_GUARDS <= N_STANCE  # a guard vector fits in a row
