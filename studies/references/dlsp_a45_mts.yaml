# Theory reference for the case dlsp_a45: crack direction 0 deg + theta_0 = -60.1 deg (estimated mixity Me = 0.33).
# Case frame, mm; angle CCW from +x. The right-hand (or upper) tip; metrics compare the tip nearest start_mm.
name: dlsp_a45_mts
case: dlsp_a45
kind: theory
estimate: true   # this project's mixity estimate, not a published angle: tables and figures say "theory (estimate)"
source: "MTS criterion (Erdogan & Sih 1963) with this project's estimated DLSP mixity, NOT published (studies/published.yaml: dlsp_mixed_mode_estimate)"
start_mm: [22.6, 0.0]
angle_deg: -60.1
length_mm: 10.0
