"""Calibrating a test rig from its records (issue 13): ``config`` reads what the calibration is
given (the rig's known parts, the records and their conditions), ``rig`` the fitted rig file
that ``bearingsim simulate --rig`` reads, ``fit`` the fit itself."""
