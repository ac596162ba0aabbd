# Theory reference for the case dlsp_a30: crack direction -15 deg + theta_0 = -49.6 deg (estimated mixity Me = 0.57).
# Case frame, mm; angle CCW from +x. The right-hand (or upper) tip; metrics compare the tip nearest start_mm.
name: dlsp_a30_mts
case: dlsp_a30
kind: theory
estimate: true   # this project's mixity estimate, not a published angle: tables and figures say "theory (estimate)"
source: "MTS criterion (Erdogan & Sih 1963) with this project's estimated DLSP mixity, NOT published (studies/published.yaml: dlsp_mixed_mode_estimate)"
start_mm: [21.83, -5.82]
angle_deg: -64.6
length_mm: 10.0
