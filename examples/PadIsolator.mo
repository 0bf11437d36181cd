// A small compressor on four rubber pads, shaken by the imbalance of its crank. The pads
// deflect by about a tenth of a millimetre: a state far below the 1 (metre) that the FMI
// default nominal assumes. No `nominal` is given on purpose; the runtime's error scale must
// find the state's magnitude itself (docs/numerics.md). The rubber stiffens with deflection
// (cubic progression), so the model is non-linear and is integrated with error control.
// Compile with `moc build examples/PadIsolator.mo`.
model PadIsolator "Compressor on rubber pad isolators, driven by its imbalance"
  parameter Real m(unit = "kg") = 120 "Mass carried by the pads";
  parameter Real k(unit = "N/m") = 4.7e5 "Stiffness of the four pads at small deflection";
  parameter Real x_p(unit = "m") = 0.5e-3 "Progression length: the secant stiffness doubles at this deflection";
  parameter Real d(unit = "N.s/m") = 400 "Damping of the four pads";
  parameter Real F0(unit = "N") = 12 "Amplitude of the imbalance force";
  parameter Real omega(unit = "rad/s") = 75 "Crank speed";
  output Real x(unit = "m", start = 0, fixed = true) "Deflection of the pads from the static position";
  output Real v(unit = "m/s", start = 0, fixed = true) "Velocity of the compressor";
  output Real F_pad(unit = "N") "Force the pads pass to the foundation";
equation
  der(x) = v;
  F_pad = k * x * (1 + (x / x_p) ^ 2) + d * v;
  m * der(v) = F0 * sin(omega * time) - F_pad;
  annotation(experiment(StartTime = 0, StopTime = 2, Tolerance = 1e-6, Interval = 0.001));
end PadIsolator;
