# The paper's run (Section 3, Figure 8): immediate step start of the motor at t = 0 (Eq. 4b,
# t_p = 0, A_n = 1), ropes slack and the load on the ground at the start, lift only, 10 s.
name: paper_step
cycles: 1
phases:
  - name: lift
    motor: up
    end: duration
    duration_s: 10.0
    start_profile: step
    start_delay_s: 0.0
    amplitude_frac: 1.0
