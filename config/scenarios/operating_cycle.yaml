# A working day in miniature: three load cycles of the 1850 kg load. Each lifts the load off
# the ground to 3 m with a soft start (raised-cosine ramp of Eq. 4a), holds it on the drum
# brake, lowers it back onto the ground with the reversed phase sequence, and rests braked.
# 3 m keeps the free rope length above 4 m with the paper's length law L = L0 - 2 h.
# Quote 'off': YAML 1.1 reads a bare off as false.
name: operating_cycle
cycles: 3
phases:
  - name: lift
    motor: up
    end: height
    height_m: 3.0
    timeout_s: 60.0
    start_profile: ramp
    start_rise_s: 1.257
  - name: hold
    motor: 'off'
    end: duration
    duration_s: 5.0
  - name: lower
    motor: down
    end: height
    height_m: 0.0
    timeout_s: 60.0
    start_profile: ramp
    start_rise_s: 1.257
  - name: rest
    motor: 'off'
    end: duration
    duration_s: 10.0
