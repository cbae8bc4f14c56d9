% The PID example in lockstep (paced = false: no wall-clock waiting; the device takes command k to
% arrive k*Ts after the boot packet), against `hilbench serve --clock lockstep --ts 0.02` or the
% AeroShield sketch in `hilbench firmware --clock lockstep --ts 0.02`: the same criteria as the
% real-time test (pid_closed_loop_test.m), and the trace written to pid_lockstep.csv in the current
% directory (t_s, angle_deg, command_pct), where run_octave_firmware_test.py compares the sketch's
% trace with serve's.
run(fullfile(fileparts(mfilename('fullpath')), 'test_setup.m'));
refs = [30 60 45];
step_s = 6;
Ts = 0.02;  % must be the device's --ts (the median dt check below catches a mismatch)
paced = false;
started = tic;
run(fullfile(client_dir, 'examples', 'pid_angle.m'));
wall_s = toc(started);

assert(~any(samples.late) && all(samples.lag == 0), 'unpaced: no sample is late');
assert_pid_settles(samples, metrics, refs, step_s, Ts);

trace = fullfile(pwd, 'pid_lockstep.csv');
f = fopen(trace, 'w');
assert(f >= 0, ['cannot write ' trace]);
fprintf(f, 't_s,angle_deg,command_pct\n');
% %.9g keeps the float32 angle and command exactly (9 significant digits).
fprintf(f, '%.6f,%.9g,%.9g\n', [samples.t, samples.y, samples.u]');
fclose(f);
fprintf('pid lockstep: settling %s s, final |err| %s deg, %d samples (%.0f s simulated) in %.1f s wall\n', ...
        mat2str([metrics.settling_s], 3), mat2str([metrics.final_error_deg], 3), numel(samples.t), ...
        numel(samples.t) * Ts, wall_s);
