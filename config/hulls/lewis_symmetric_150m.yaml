# rollyaw_ros hull file (format rollyaw_hull/1). Lengths in m, rho in kg/m^3, I46 in kg m^2.
# Lewis sections mirrored about midships: strip theory gives A46 = B46 = F6 = 0 for it in beam seas.
format: rollyaw_hull/1
name: Fore-aft symmetric Lewis hull 150 x 20.06 x 9.88 m
rho: 1025.0
g: 9.81
fore_aft_symmetric: true
mass_properties:
  kg: 6.0
  r44: 6.87
  r66: 37.5
  i46: 0.0
sections:       # x forward (m); Lewis forms: waterline beam, draught (m), area coefficient
  - {x: -75, lewis: {beam: 3.0090, draught: 8.8920, area_coefficient: 0.7200}}
  - {x: -67.5, lewis: {beam: 8.8728, draught: 9.3549, area_coefficient: 0.7675}}
  - {x: -60, lewis: {beam: 13.0759, draught: 9.6210, area_coefficient: 0.8100}}
  - {x: -52.5, lewis: {beam: 15.9661, draught: 9.7638, area_coefficient: 0.8475}}
  - {x: -45, lewis: {beam: 17.8502, draught: 9.8339, area_coefficient: 0.8800}}
  - {x: -37.5, lewis: {beam: 18.9943, draught: 9.8646, area_coefficient: 0.9075}}
  - {x: -30, lewis: {beam: 19.6235, draught: 9.8760, area_coefficient: 0.9300}}
  - {x: -22.5, lewis: {beam: 19.9219, draught: 9.8793, area_coefficient: 0.9475}}
  - {x: -15, lewis: {beam: 20.0327, draught: 9.8799, area_coefficient: 0.9600}}
  - {x: -7.5, lewis: {beam: 20.0583, draught: 9.8800, area_coefficient: 0.9675}}
  - {x: 0, lewis: {beam: 20.0600, draught: 9.8800, area_coefficient: 0.9700}}
  - {x: 7.5, lewis: {beam: 20.0583, draught: 9.8800, area_coefficient: 0.9675}}
  - {x: 15, lewis: {beam: 20.0327, draught: 9.8799, area_coefficient: 0.9600}}
  - {x: 22.5, lewis: {beam: 19.9219, draught: 9.8793, area_coefficient: 0.9475}}
  - {x: 30, lewis: {beam: 19.6235, draught: 9.8760, area_coefficient: 0.9300}}
  - {x: 37.5, lewis: {beam: 18.9943, draught: 9.8646, area_coefficient: 0.9075}}
  - {x: 45, lewis: {beam: 17.8502, draught: 9.8339, area_coefficient: 0.8800}}
  - {x: 52.5, lewis: {beam: 15.9661, draught: 9.7638, area_coefficient: 0.8475}}
  - {x: 60, lewis: {beam: 13.0759, draught: 9.6210, area_coefficient: 0.8100}}
  - {x: 67.5, lewis: {beam: 8.8728, draught: 9.3549, area_coefficient: 0.7675}}
  - {x: 75, lewis: {beam: 3.0090, draught: 8.8920, area_coefficient: 0.7200}}
