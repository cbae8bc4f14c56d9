classdef AeroShieldHost < handle
  % AeroShieldHost  Host side of the AeroShield serial protocol (real device or hilbench serve).
  %
  %   h = AeroShieldHost(port)                 % 115200 baud, wait up to 5 s for the banner
  %   h = AeroShieldHost(port, baud, 'Timeout', 1, 'BannerTimeout', 5)
  %   h = AeroShieldHost('tcp://HOST:PORT')    % hilbench serve --tcp HOST:PORT on another machine:
  %                                            % tcpclient, no serial driver; baud is not used
  %   p = h.BootPacket;                        % the unsolicited packet sent after the banner
  %   p = h.step(u);                           % send u (%) as one float32, return the 24-byte reply
  %   h.close();
  %
  % Opening the port resets the MCU (DTR on the Uno, the open itself on hilbench). After the banner
  % line "--- MCU starting ---" CR LF the device sends one packet, then answers every 4-byte command
  % with exactly one 24-byte packet. There is no framing: after a timeout or a short packet the byte
  % stream may be misaligned, so close the host and open a new one (which resets the device).
  %
  % Packets are structs with fields (layout: fixtures/protocols/aeroshield.json, little endian):
  %   time           u32  us   micros() when the loop found the command (wraps at 2^32)
  %   output         f32  deg  pendulum angle relative to the angle at boot
  %   control        f32  %    the 4 command bytes echoed raw
  %   potentiometer  f32  %    the knob (A3) in percent
  %   control_time   u32  us   micros() right after the actuator write
  %   dt             u32  us   time minus the previous packet's time (0 in the boot packet)
  %   raw            uint8(1x24) the bytes as received (compare raw(9:12) for a bit-exact echo)
  % Numeric fields are doubles (exact for u32 and f32 values); raw keeps the bits.
  %
  % Errors (identifier: message says what happened):
  %   hilbench:noBanner     the port could not be opened, or no banner line arrived in time
  %   hilbench:timeout      no byte of a reply arrived within Timeout
  %   hilbench:shortPacket  a reply stopped after fewer than 24 bytes
  %   hilbench:badCommand   step() was given something that is not a real scalar
  %   hilbench:badBaud      (Octave) a rate its serialport cannot set, such as the device's 250000
  %   hilbench:bigEndian    the host is big endian (typecast assumes little endian)
  %
  % Works in MATLAB R2020b+ and in GNU Octave 7 with the instrument-control package: it uses only
  % serialport or tcpclient, read, write and NumBytesAvailable, which both implement for both.
  % Octave's serialport cannot set 250000 baud (see README.md): run hilbench with --baud auto.

  properties (Constant)
    Banner = '--- MCU starting ---';
    PacketSize = 24;
    CommandSize = 4;
    % Field layout of the 24-byte packet: name, type, byte offset (0-based). Must match
    % fixtures/protocols/aeroshield.json; tests/clients/octave checks it against the file.
    Layout = {'time', 'uint32', 0; 'output', 'single', 4; 'control', 'single', 8; ...
              'potentiometer', 'single', 12; 'control_time', 'uint32', 16; 'dt', 'uint32', 20};
  end

  properties (SetAccess = private)
    PortName = '';
    BaudRate = 115200;
    Timeout = 1;          % s, per reply
    BannerTimeout = 5;    % s, from the open to the end of the boot packet
    BootPacket = [];      % the packet that follows the banner
    BannerText = '';      % the banner line as received, without CR LF
    LastCommand = zeros(1, 4, 'uint8');  % the 4 bytes step() last wrote
    Steps = 0;            % commands sent since the open
  end

  properties (Access = private)
    Port = [];
    PortTimeout = NaN;    % what Port.Timeout was last set to (setting it costs a termios call)
  end

  methods
    function obj = AeroShieldHost(port, baud, varargin)
      if nargin < 2 || isempty(baud)
        baud = 115200;
      end
      for k = 1:2:numel(varargin)
        switch lower(varargin{k})
          case 'timeout'
            obj.Timeout = varargin{k + 1};
          case 'bannertimeout'
            obj.BannerTimeout = varargin{k + 1};
          otherwise
            error('hilbench:badOption', 'AeroShieldHost: unknown option ''%s'' (known: Timeout, BannerTimeout)', varargin{k});
        end
      end
      if ~(isnumeric(obj.Timeout) && isscalar(obj.Timeout) && obj.Timeout > 0) || ...
         ~(isnumeric(obj.BannerTimeout) && isscalar(obj.BannerTimeout) && obj.BannerTimeout > 0)
        error('hilbench:badOption', 'AeroShieldHost: Timeout and BannerTimeout must be positive numbers of seconds');
      end
      [~, ~, endian] = computer();
      if endian ~= 'L'
        error('hilbench:bigEndian', 'AeroShieldHost: this host is big endian; the decoder assumes little endian');
      end
      obj.PortName = char(port);
      obj.BaudRate = baud;
      AeroShieldHost.loadOctavePackage();
      [host, tcpPort] = AeroShieldHost.parseTcpUrl(obj.PortName);
      try
        if isempty(host)
          AeroShieldHost.checkOctaveBaud(baud);
          obj.Port = serialport(obj.PortName, baud);
        else
          % The raw byte stream of `hilbench serve --tcp`: connecting resets the device as opening a
          % port does, and there is no line speed to set.
          obj.Port = tcpclient(host, tcpPort);
        end
      catch err
        if strcmp(err.identifier, 'hilbench:badBaud')
          rethrow(err);
        end
        error('hilbench:noBanner', 'no banner: cannot open ''%s'' at %d baud (%s). Is hilbench serve (or the device) running on that path?', ...
              obj.PortName, baud, err.message);
      end
      try
        % No flush here: a fast boot (hilbench in lockstep) can have sent the banner already. Bytes
        % from before the reset are skipped by the banner search instead.
        obj.waitForBanner();
        obj.BootPacket = obj.readPacket(obj.Timeout, 'the boot packet');
      catch err
        obj.close();
        rethrow(err);
      end
    end

    function p = step(obj, u)
      % Send one command (percent; sent as float32 exactly as given, NaN and out-of-range included)
      % and return the device's reply.
      if ~isnumeric(u) || ~isscalar(u) || ~isreal(u)
        error('hilbench:badCommand', 'step: the command must be a real numeric scalar (percent), got a %s of size %s', ...
              class(u), mat2str(size(u)));
      end
      obj.requireOpen();
      bytes = typecast(single(u), 'uint8');
      write(obj.Port, bytes, 'uint8');
      obj.LastCommand = bytes;
      obj.Steps = obj.Steps + 1;
      p = obj.readPacket(obj.Timeout, sprintf('the reply to command %d (%g %%)', obj.Steps, double(u)));
    end

    function close(obj)
      % Close the port (idempotent). A later step() raises an error.
      obj.Port = [];
    end

    function tf = isOpen(obj)
      tf = ~isempty(obj.Port);
    end

    function delete(obj)
      obj.close();
    end
  end

  methods (Static)
    function p = decode(raw)
      % Decode one 24-byte packet (uint8 vector) into the struct described above.
      raw = uint8(raw(:)');
      if numel(raw) ~= AeroShieldHost.PacketSize
        error('hilbench:shortPacket', 'decode: a packet is %d bytes, got %d', AeroShieldHost.PacketSize, numel(raw));
      end
      p = struct();
      layout = AeroShieldHost.Layout;
      for k = 1:size(layout, 1)
        offset = layout{k, 3};
        p.(layout{k, 1}) = double(typecast(raw(offset + 1:offset + 4), layout{k, 2}));
      end
      p.raw = raw;
    end

    function [host, port] = parseTcpUrl(name)
      % 'tcp://HOST:PORT' -> HOST, PORT (a number); anything else -> '', [] (a serial port name).
      host = '';
      port = [];
      if numel(name) < 6 || ~strcmpi(name(1:6), 'tcp://')
        return;
      end
      rest = name(7:end);
      colon = find(rest == ':', 1, 'last');
      if ~isempty(colon)
        port = str2double(rest(colon + 1:end));
      end
      if isempty(colon) || colon == 1 || isnan(port) || port ~= round(port) || port < 1 || port > 65535
        error('hilbench:badPort', 'AeroShieldHost: expected tcp://HOST:PORT, got ''%s''', name);
      end
      host = rest(1:colon - 1);
    end

    function checkOctaveBaud(baud)
      % Octave's serialport knows only the standard termios rates. Asked for another one it raises
      % "baud rate not supported" but leaves the port open until Octave exits, so the device is not
      % reset by the next open and no banner comes: refuse such a rate before opening anything.
      if ~exist('OCTAVE_VERSION', 'builtin')
        return;
      end
      supported = [50 75 110 134 150 200 300 600 1200 1800 2400 4800 9600 19200 38400 57600 115200 230400 ...
                   460800 500000 576000 921600 1000000 1152000 2000000 3000000 3500000 4000000];
      if ~any(baud == supported)
        error('hilbench:badBaud', ['Octave''s serialport cannot set %g baud (standard termios rates only, e.g. 115200 or 230400). ', ...
              'Against hilbench, run `hilbench serve --baud auto` and open at 115200.'], baud);
      end
    end

    function loadOctavePackage()
      % MATLAB has serialport and tcpclient built in; Octave needs the instrument-control package.
      if exist('OCTAVE_VERSION', 'builtin') && ~exist('serialport')
        try
          pkg('load', 'instrument-control');
        catch err
          error('hilbench:noInstrumentControl', 'Octave needs the instrument-control package (Debian: octave-instrument-control): %s', err.message);
        end
      end
    end
  end

  methods (Access = private)
    function requireOpen(obj)
      if isempty(obj.Port)
        error('hilbench:closed', 'AeroShieldHost: the port %s is closed', obj.PortName);
      end
    end

    function waitForBanner(obj)
      % Byte by byte up to the LF, so that the boot packet right behind it stays in the buffer.
      % Anything before the banner (a previous session's packets, boot noise) is skipped.
      started = tic;
      line = zeros(1, 0, 'uint8');
      seen = 0;
      while true
        remaining = obj.BannerTimeout - toc(started);
        if remaining <= 0
          error('hilbench:noBanner', ['no banner: ''%s'' sent %d bytes but no line "%s" within %g s ', ...
                '(no device behind the port, wrong baud rate, a boot longer than BannerTimeout, or another program ', ...
                '(or an AeroShieldHost not closed) holding the port open, so that opening it did not reset the device)'], ...
                obj.PortName, seen, obj.Banner, obj.BannerTimeout);
        end
        b = obj.readUpTo(1, min(0.5, remaining));
        if isempty(b)
          continue;
        end
        seen = seen + 1;
        if b == 10
          text = char(line);
          if ~isempty(text) && text(end) == char(13)
            text = text(1:end - 1);
          end
          if ~isempty(strfind(text, obj.Banner))
            obj.BannerText = text;
            return;
          end
          line = zeros(1, 0, 'uint8');
        elseif numel(line) < 256
          line(end + 1) = b;
        end
      end
    end

    function setPortTimeout(obj, timeout)
      if timeout ~= obj.PortTimeout
        obj.Port.Timeout = timeout;
        obj.PortTimeout = timeout;
      end
    end

    function p = readPacket(obj, timeout, what)
      raw = obj.readUpTo(AeroShieldHost.PacketSize, timeout);
      if isempty(raw)
        error('hilbench:timeout', 'timeout: no byte of %s arrived within %g s from %s', what, timeout, obj.PortName);
      elseif numel(raw) < AeroShieldHost.PacketSize
        error('hilbench:shortPacket', 'short packet: %s stopped after %d of %d bytes (no more within %g s) from %s', ...
              what, numel(raw), AeroShieldHost.PacketSize, timeout, obj.PortName);
      end
      p = AeroShieldHost.decode(raw);
    end

    function bytes = readUpTo(obj, n, timeout)
      % Up to n bytes, waiting at most about timeout for them. Bytes already buffered are read
      % without blocking. MATLAB's read returns nothing (with a warning) on a timeout and Octave's
      % returns what it got, so what arrived is picked up through NumBytesAvailable either way.
      bytes = zeros(1, 0, 'uint8');
      started = tic;
      while numel(bytes) < n
        need = n - numel(bytes);
        available = obj.Port.NumBytesAvailable;
        if available > 0
          chunk = read(obj.Port, min(available, need), 'uint8');
        elseif toc(started) >= timeout
          break;
        else
          obj.setPortTimeout(timeout);
          chunk = read(obj.Port, need, 'uint8');
          if isempty(chunk) && obj.Port.NumBytesAvailable == 0
            break;
          end
        end
        bytes = [bytes, uint8(chunk(:)')]; %#ok<AGROW>
      end
    end
  end
end
