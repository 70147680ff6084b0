"""Rows of the stance work array ``W`` (shape (N_WORK, N_STANCE)) shared by the methods."""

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
N_WORK = D0 + N_DENSE_COEF
