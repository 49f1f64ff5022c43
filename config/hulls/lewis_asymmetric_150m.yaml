# rollyaw_ros hull file (format rollyaw_hull/1). Lengths in m, rho in kg/m^3, I46 in kg m^2.
# Lewis sections with a fine bow and a full stern: A46, B46 and F6 are not zero.
format: rollyaw_hull/1
name: Asymmetric Lewis hull 150 x 20.06 x 9.88 m (fine bow, full stern)
rho: 1025.0
g: 9.81
mass_properties:
  kg: 6.0
  r44: 6.87
  r66: 37.5
  i46: 0.0
sections:       # x forward (m); Lewis forms: waterline beam, draught (m), area coefficient
  - {x: -75, lewis: {beam: 10.0300, draught: 8.8920, area_coefficient: 0.8500}}
  - {x: -67.5, lewis: {beam: 14.7296, draught: 9.3549, area_coefficient: 0.8728}}
  - {x: -60, lewis: {beam: 17.4307, draught: 9.6210, area_coefficient: 0.8932}}
  - {x: -52.5, lewis: {beam: 18.8800, draught: 9.7638, area_coefficient: 0.9112}}
  - {x: -45, lewis: {beam: 19.5920, draught: 9.8339, area_coefficient: 0.9268}}
  - {x: -37.5, lewis: {beam: 19.9033, draught: 9.8646, area_coefficient: 0.9400}}
  - {x: -30, lewis: {beam: 20.0189, draught: 9.8760, area_coefficient: 0.9508}}
  - {x: -22.5, lewis: {beam: 20.0527, draught: 9.8793, area_coefficient: 0.9592}}
  - {x: -15, lewis: {beam: 20.0594, draught: 9.8799, area_coefficient: 0.9652}}
  - {x: -7.5, lewis: {beam: 20.0600, draught: 9.8800, area_coefficient: 0.9688}}
  - {x: 0, lewis: {beam: 20.0600, draught: 9.8800, area_coefficient: 0.9700}}
  - {x: 7.5, lewis: {beam: 20.0409, draught: 9.8800, area_coefficient: 0.9670}}
  - {x: 15, lewis: {beam: 19.9075, draught: 9.8799, area_coefficient: 0.9580}}
  - {x: 22.5, lewis: {beam: 19.5455, draught: 9.8793, area_coefficient: 0.9430}}
  - {x: 30, lewis: {beam: 18.8404, draught: 9.8760, area_coefficient: 0.9220}}
  - {x: 37.5, lewis: {beam: 17.6779, draught: 9.8646, area_coefficient: 0.8950}}
  - {x: 45, lewis: {beam: 15.9437, draught: 9.8339, area_coefficient: 0.8620}}
  - {x: 52.5, lewis: {beam: 13.5234, draught: 9.7638, area_coefficient: 0.8230}}
  - {x: 60, lewis: {beam: 10.3028, draught: 9.6210, area_coefficient: 0.7780}}
  - {x: 67.5, lewis: {beam: 6.1674, draught: 9.3549, area_coefficient: 0.7270}}
  - {x: 75, lewis: {beam: 1.0030, draught: 8.8920, area_coefficient: 0.6700}}
