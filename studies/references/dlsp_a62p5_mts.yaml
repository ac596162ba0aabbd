# Theory reference for the case dlsp_a62p5: pure mode II: crack direction 17.5 deg + theta_0 = -70.5 deg.
# Case frame, mm; angle CCW from +x. The right-hand (or upper) tip; metrics compare the tip nearest start_mm.
name: dlsp_a62p5_mts
case: dlsp_a62p5
kind: theory
source: "MTS criterion, Erdogan & Sih (1963); pure mode II -> theta_0 = -70.5 deg (studies/published.yaml: mts_kink_angle); alpha = 62.5 deg is pure mode II (Ayatollahi & Aliha 2009)"
start_mm: [21.56, 6.77]
angle_deg: -53.0
length_mm: 10.0
