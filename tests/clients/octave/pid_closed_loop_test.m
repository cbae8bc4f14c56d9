% The PID example closes the loop in real time against hilbench serve: every reference step
% settles within +-2 deg in 5 s, and every packet echoes its command bit for bit.
run(fullfile(fileparts(mfilename('fullpath')), 'test_setup.m'));
refs = [30 60 45];
step_s = 6;
run(fullfile(client_dir, 'examples', 'pid_angle.m'));

assert_pid_settles(samples, metrics, refs, step_s, Ts);
fprintf('pid: settling %s s, final |err| %s deg, median lag %.2f ms, late samples %d\n', ...
        mat2str([metrics.settling_s], 3), mat2str([metrics.final_error_deg], 3), 1e3 * median(samples.lag), sum(samples.late));
