% PID_ANGLE  PID control of the AeroShield pendulum angle: reference steps 30 -> 60 -> 45 deg.
%
% Start the emulated device first (Octave cannot open 250000 baud, so let it follow the host):
%   build/hilbench serve --baud auto            % prints: ready ./aeroshield.tty -> /dev/pts/N ...
% then, from clients/matlab/examples:
%   octave-cli pid_angle.m                      % or run pid_angle in MATLAB
%
% Set any of these before running the script to change them (the tests do): port, baud, refs,
% step_s, Ts, gains, paced. The port defaults to $HILBENCH_PORT, else ./aeroshield.tty. Against a real
% AeroShield use its serial port and the baud its sketch was built for. paced (default true) waits
% for each sample instant on the wall clock; paced = false sends each command as soon as the previous
% reply is in, for a device in simulated time (`hilbench serve --clock lockstep --ts 0.02` or
% `hilbench firmware ... --clock lockstep --ts 0.02`, which take command k to arrive k*Ts after the
% boot packet); the loop then runs as fast as the device answers.
here = fileparts(mfilename('fullpath'));
addpath(fullfile(here, '..'));  % AeroShieldHost

if ~exist('port', 'var')
  port = getenv('HILBENCH_PORT');
  if isempty(port), port = './aeroshield.tty'; end
end
if ~exist('baud', 'var'), baud = 115200; end
if ~exist('refs', 'var'), refs = [30 60 45]; end        % deg
if ~exist('step_s', 'var'), step_s = 6; end             % s per reference
if ~exist('Ts', 'var'), Ts = 0.02; end                  % s, sample period
if ~exist('paced', 'var'), paced = true; end            % false: lockstep, no wall-clock waiting
if ~exist('gains', 'var')
  % Tuned against hilbench's identified AeroShield model: the loop has the motor lag (92 ms) and
  % about one sample of delay (the angle arrives with the reply, the next command goes out Ts
  % later), so the proportional and derivative gains stay small and the integrator does the work.
  % Gains from half to 1.5x these still settle (see README.md).
  gains = struct('Kp', 0.05, 'Ki', 0.6, 'Kd', 0.03, 'Tf', 0.01);  % %/deg, %/(deg s), % s/deg, s
end

host = AeroShieldHost(port, baud);
fprintf('banner "%s"; boot packet: angle %.2f deg, potentiometer %.1f %%\n', host.BannerText, ...
        host.BootPacket.output, host.BootPacket.potentiometer);
try
  samples = pid_steps(host, refs, step_s, gains, Ts, paced, true);
  host.step(0);  % motor off before letting go of the port
catch err
  host.close();
  rethrow(err);
end
host.close();

metrics = step_metrics(samples, refs, step_s, 2);
fprintf('\n%8s %12s %14s %16s\n', 'ref deg', 'settle s', 'overshoot deg', 'final |err| deg');
for i = 1:numel(metrics)
  fprintf('%8.1f %12.2f %14.2f %16.2f\n', metrics(i).ref, metrics(i).settling_s, ...
          metrics(i).overshoot_deg, metrics(i).final_error_deg);
end
fprintf('%d samples, %d started more than one period late; every echo equal to its command: %s\n', ...
        numel(samples.t), sum(samples.late), mat2str(all(samples.echo_ok)));
