# Google Benchmark programs (not tests): run them by hand, see README "Measured figures".
