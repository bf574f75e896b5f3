"""Seed table 2: the layered atmosphere based on the 1976 and 1962 U.S. Standard Atmospheres.

The only copy of the table in the package (seed section 6.3.2, after Tewari, *Atmospheric and
Space Flight Dynamics*). Values exactly as printed, in the table's own units: geometric layer-base
altitude h_i [km], base temperature T_i [K], gas constant R_i [J/(kg K)] and thermal lapse rate
a_i [K/km]. Layer i spans [h_i, h_{i+1}); layer 21 starts at 700 km and has no upper bound.

Note: the printed lapse rates do not carry T_i into T_{i+1} (e.g. 288.15 - 6.5 * 11.0191 =
216.53 K, not 216.65 K; 1432.1 + 3.3 * 100 = 1762.1 K, not 1487.4 K at 400 km).
``launchtraj.physics.atmosphere`` explains how the model deals with that.
"""

import numpy as np

SEED_TABLE_2 = np.array([
    # h_i [km]  T_i [K]   R_i [J/(kg K)]  a_i [K/km]
    [0.0,       288.15,   287.0,          -6.5],
    [11.0191,   216.65,   287.0,          0.0],
    [20.0631,   216.65,   287.0,          1.0],
    [32.1619,   228.65,   287.0,          2.8],
    [47.3501,   270.65,   287.0,          0.0],
    [51.4125,   270.65,   287.0,          -2.8],
    [71.8020,   214.65,   287.02,         -2.0],
    [86.0,      186.946,  287.02,         1.693],
    [100.0,     210.02,   287.84,         5.0],
    [110.0,     257.0,    291.06,         10.0],
    [120.0,     349.49,   308.79,         20.0],
    [150.0,     892.79,   311.80,         15.0],
    [160.0,     1022.2,   313.69,         10.0],
    [170.0,     1103.4,   321.57,         7.0],
    [190.0,     1205.4,   336.68,         5.0],
    [230.0,     1322.3,   366.84,         4.0],
    [300.0,     1432.1,   416.88,         3.3],
    [400.0,     1487.4,   463.36,         2.6],
    [500.0,     1506.1,   493.63,         1.7],
    [600.0,     1506.1,   514.08,         1.1],
    [700.0,     1507.6,   514.08,         0.0],
])
"""Seed table 2, shape (21, 4): columns h_i [km], T_i [K], R_i [J/(kg K)], a_i [K/km]."""
