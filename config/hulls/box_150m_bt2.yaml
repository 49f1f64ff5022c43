# rollyaw_ros hull file (format rollyaw_hull/1). Lengths in m, rho in kg/m^3, I46 in kg m^2.
# A box barge with the principal dimensions of the paper's 150 m vessel (Baghfalaki et al. 2012, Sec. 5):
# L 150 m, B 20.06 m, T 9.88 m, so B/T = 2.03 as in Vugts' (1968) rectangle. Its block coefficient is 1,
# so its displacement (30,470 t) exceeds the paper's 19,190 t; every section is the same rectangle.
format: rollyaw_hull/1
name: Box barge 150 x 20.06 x 9.88 m (B/T = 2)
provenance: >-
  Rectangular sections with the principal dimensions of the paper's vessel, for the B/T = 2
  comparison of docs/strip_theory.md.
rho: 1025.0
g: 9.81
fore_aft_symmetric: true
mass_properties:
  kg: 7.0        # m above the keel (GM = KB + BM - KG = 4.94 + 3.39 - 7.0 = 1.33 m)
  r44: 6.87      # m, roll radius of gyration (0.34 B, as fitted for the paper's vessel)
  r66: 42.7      # m, yaw radius of gyration (0.285 L)
  i46: 0.0       # kg m^2
sections:       # x forward (m); offsets [y, z] of the port half from keel to waterline (m)
  - {x: -75, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -67.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -60, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -52.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -45, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -37.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -30, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -22.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -15, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: -7.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 0, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 7.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 15, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 22.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 30, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 37.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 45, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 52.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 60, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 67.5, offsets: [[10.03, -9.88], [10.03, 0.0]]}
  - {x: 75, offsets: [[10.03, -9.88], [10.03, 0.0]]}
