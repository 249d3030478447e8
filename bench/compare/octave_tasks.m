% The GNU Octave side of scripts/bench-compare.sh: the tasks of bench/compare/compare_bench.cpp
% on the same problems (problems.m and arx_data.csv written by compare_bench --write-problems
% into problem_dir). Prints "octave <task> <median microseconds per call> <function>" lines.
1;
pkg load control;

function t_us = time_task (f)
  % x = f (): with an output, margin and lsim compute without plotting
  x = f ();  % warm-up (loads functions)
  tic; x = f (); t1 = toc;
  reps = max (1, min (5000, ceil (0.05 / max (t1, 1e-7))));
  n = 7 - 4 * (t1 > 0.5);  % three samples of a task that takes seconds
  samples = zeros (1, n);
  for s = 1:n
    tic;
    for i = 1:reps
      x = f ();
    end
    samples(s) = toc / reps;
  end
  t_us = median (samples) * 1e6;
end

% Magnitude in dB and the continuous phase, what fesctl's frequency_response returns beside the
% complex values: bode's unwrapped phase and its magnitude in dB.
function x = bode_db (G, w)
  [mag, pha] = bode (G, w);
  db = 20 * log10 (mag);  % (not inside the braces: there a space separates elements)
  x = {db, pha};
end

function report (name, t_us, note)
  printf ("octave %s %.6g %s\n", name, t_us, note);
end

source (fullfile (problem_dir, "problems.m"));

% LQ design of the M1 cadence loop: state feedback for J = sum (S_d y)^2 + rho (R_d u)^2 on the
% plant q^-nk B S_d / (A R_d) (fesctl's synthesize solves the same cost by spectral
% factorisation and adds the observer, the Diophantine equation and the pre-filter).
aug = ss (filt (conv (m1_Bd, m1_Sd), conv (m1_A, m1_Rd), 0.05));
[a, b, c, d] = ssdata (aug);
t_lq = time_task (@() dlqr (a, b, c' * c, m1_rho));
report ("LqgDesign", t_lq, sprintf ("dlqr,%d-states", rows (a)));

% Pole placement of the motor loop (thesis 5.7): the augmented plant of (2.30), closed-loop
% poles from A_cl (padded with 0.1, 0.2, ... to the state dimension).
pp = ss (filt (motor_Bbar, motor_Abar, 0.02));
[a2, b2] = ssdata (pp);
poles = roots (motor_Acl);
extra = 0.1 * (1:(rows (a2) - numel (poles)))';
poles = [poles; extra];
report ("PolePlacement", time_task (@() place (a2, b2, poles)), sprintf ("place,%d-states", rows (a2)));

% Margins of the M1 feedback loop.
L = filt (m1_BS, m1_AR, 0.05);
[gm, pm, wpc, wgc] = margin (L);
t_margin = time_task (@() margin (L));
report ("Margins", t_margin, sprintf ("margin:gm=%.4g@%.4grad/s,pm=%.4g@%.4grad/s", gm, wpc, pm, wgc));
report ("LqgDesignWithMargins", t_lq + t_margin, "dlqr+margin");

% Frequency response of M1 at 1000 frequencies.
G = filt (m1_Bd, m1_A, 0.05);
w = logspace (-2, log10 (pi / 0.05), 1000);
t_fr = time_task (@() freqresp (G, w));
report ("FrequencyResponse1000", time_task (@() bode_db (G, w)), "bode+dB");
report ("FrequencyResponse1000Values", t_fr, "freqresp");

% One hour at 20 Hz of the closed M1 loop (72000 samples, steps of 10 rpm every minute).
Tcl = filt (m1_closed_num, m1_closed_den, 0.05);
k = 0:71999;
r = 40 + 10 * mod (floor (k / 1200), 2);
report ("ClosedLoopHour20Hz", time_task (@() lsim (Tcl, r)), "lsim");

% ARX (2,1), nk = 2, on the 4000-sample data set.
data = csvread (fullfile (problem_dir, "arx_data.csv"));
dat = iddata (data(:, 2), data(:, 1), 0.05);
report ("Arx4000", time_task (@() arx (dat, "na", 2, "nb", 1, "nk", 2)), "arx");
