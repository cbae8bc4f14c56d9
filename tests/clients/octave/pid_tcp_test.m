% The PID example over the network: AeroShieldHost('tcp://127.0.0.1:PORT') (tcpclient, no serial port)
% against hilbench serve --tcp closes the loop in real time; both steps settle within +-2 deg in 5 s
% and every packet echoes its command bit for bit.
run(fullfile(fileparts(mfilename('fullpath')), 'test_setup.m'));
if isempty(strfind(port, 'tcp://'))
  error('test:setup', 'expected a tcp:// port from run_octave_test.py --tcp, got %s', port);
end
refs = [30 60];
step_s = 6;
run(fullfile(client_dir, 'examples', 'pid_angle.m'));

assert_pid_settles(samples, metrics, refs, step_s, Ts);
fprintf('pid over %s: settling %s s, final |err| %s deg, median lag %.2f ms\n', port, ...
        mat2str([metrics.settling_s], 3), mat2str([metrics.final_error_deg], 3), 1e3 * median(samples.lag));
