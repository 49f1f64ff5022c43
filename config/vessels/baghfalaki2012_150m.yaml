# rollyaw_ros vessel file (format rollyaw_vessel/1). The embedded default vessel.
#
# Every number below is in the unit system named by `units:`; the table in docs/vessel_format.md lists
# what each unit system means for each field. The loader converts to SI (kg, N, m, s, rad) on load.
format: rollyaw_vessel/1
name: Baghfalaki, Das & Das (2012) 150 m floating body
provenance: >-
  M. Baghfalaki, S. K. Das, S. N. Das, "Analytical model to determine response amplitude operator of a
  floating body for coupled roll and yaw motions and frequency-based analysis", Int. J. Applied Mechanics
  4(4) (2012) 1250044, doi:10.1142/S1758825112500445. Particulars from Sec. 5; added mass and damping from
  Table 1 (beam seas, zero speed; A46 at 0.30 rad/s corrected from the misprinted -0698750 to -10698750).
  The paper prints neither the inertias nor the exciting moments: I44, I66, I46 are the least-squares fit of
  Eqs. (28), (29), (31), (35) to Tables 2 and 3 (shared SPEC section 8); the exciting moments are Table 3
  Case C f4, f6 (two decimals) times m44 = I44 + A44 and m66 = I66 + A66, phase 0.
units: tonne            # tonne-based: t, t*m^2, t*m^2/s, kN*m per m of wave amplitude, t/m^3
particulars:
  length: 150.0         # m, length between perpendiculars
  beam: 20.06           # m
  draught: 9.88         # m
  mass: 19190.0         # t, displacement (rho * volume)
  zg: -3.83             # m, z of the centre of gravity, positive up from the still-water level
  gm: 4.0               # m, transverse metacentric height
  rho: 1.025            # t/m^3, water density (only the displaced volume depends on it)
  g: 9.81               # m/s^2
inertia:                # about the axes of SPEC section 1 (origin on the waterline)
  i44: 9.048e5          # t*m^2, roll moment of inertia (radius of gyration 6.87 m = 0.34 B)
  i66: 3.504e7          # t*m^2, yaw moment of inertia (radius of gyration 42.7 m = 0.285 L)
  i46: 6.46e4           # t*m^2, roll-yaw product of inertia; enters M as -i46 (Eq. 7)
coefficients:
  csv: baghfalaki2012_table1.csv   # relative to this file; columns omega, A44, A46, A66, B44, B46, B66
excitation:
  # The paper prints the exciting moments only normalized (Eq. 35): f4 = F4/m44, f6 = F6/m66, in
  # rad/s^2 per m of wave amplitude, one value per table row. The loader forms F4 = f4*m44, F6 = f6*m66.
  normalized:
    f4: [0.01, 0.02, 0.03, 0.04, 0.04, 0.04, 0.04, 0.05, 0.05, 0.04, 0.04, 0.03]
    f6: [0.01, 0.01, 0.01, 0.01, 0.01, 0.02, 0.02, 0.02, 0.03, 0.03, 0.02, 0.02]
    phase_deg: 0.0      # epsilon of Eq. (10), the same for F4 and F6
