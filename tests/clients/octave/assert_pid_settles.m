function assert_pid_settles(samples, metrics, refs, step_s, Ts)
% ASSERT_PID_SETTLES  The acceptance criteria of the PID example (pid_angle.m), shared by the tests
% that run it in real time and in lockstep: one sample per period, every reply echoing its command bit
% for bit, every reference step settled within +-2 deg in 5 s and ending within 2 deg, and the
% device's own clock seeing the host's period.
  assert(numel(samples.t) == round(numel(refs) * step_s / Ts), 'one sample per period');
  bad_echo = find(~samples.echo_ok);
  assert(isempty(bad_echo), sprintf('echo differs from the command at samples %s', mat2str(bad_echo(1:min(end, 10)))));
  for i = 1:numel(metrics)
    assert(metrics(i).settling_s <= 5, sprintf('step to %g deg settled after %g s (limit 5 s)', refs(i), metrics(i).settling_s));
    assert(metrics(i).final_error_deg <= 2, sprintf('step to %g deg ends %g deg off', refs(i), metrics(i).final_error_deg));
  end
  % Whatever the host's jitter (real time) or speed (lockstep), the device's dt is the period.
  median_dt = median(samples.device_dt(2:end));
  assert(abs(median_dt - Ts) < 0.002, sprintf('median device dt %g s, expected %g s', median_dt, Ts));
end
