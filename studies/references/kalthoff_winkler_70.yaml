# Theory reference for the case kalthoff_winkler: upper notch tip; crack at 70 deg to the notch (+x), towards +y.
# Case frame, mm; angle CCW from +x. The right-hand (or upper) tip; metrics compare the tip nearest start_mm.
name: kalthoff_winkler_70
case: kalthoff_winkler
kind: theory
source: "Kalthoff J.F. (2000), Int. J. Fract. 101:1 (Kalthoff & Winkler experiments): initiation angle ~70 deg (studies/published.yaml: kalthoff_winkler_angle)"
start_mm: [50.0, 25.0]
angle_deg: 70.0
length_mm: 10.0
