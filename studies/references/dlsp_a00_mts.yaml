# Theory reference for the case dlsp_a00: pure mode I: theta_0 = 0; crack direction -45 deg.
# Case frame, mm; angle CCW from +x. The right-hand (or upper) tip; metrics compare the tip nearest start_mm.
name: dlsp_a00_mts
case: dlsp_a00
kind: theory
source: "MTS criterion, Erdogan & Sih (1963), J. Basic Eng. 85:519; pure mode I -> theta_0 = 0 (studies/published.yaml: mts_kink_angle)"
start_mm: [16.01, -15.91]
angle_deg: -45.0
length_mm: 10.0
