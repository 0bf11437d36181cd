// A power unit on an adaptive support that switches between two damping settings with the
// crankshaft speed, with hysteresis, and a rubber bump stop that limits its travel: the hybrid
// parts of moc's Modelica (when-equations, pre, relations that generate events).
// Compile with `moc build examples/SwitchedMount.mo`.
model SwitchedMount "Power unit of a D-243 engine on a two-setting adaptive support with a bump stop"
  parameter Real m(unit = "kg") = 430 "Mass of the power unit";
  parameter Real c(unit = "N/m") = 300e3 "Support stiffness";
  parameter Real alpha_soft(unit = "N.s/m") = 1000 "Damping of the soft setting (high speeds)";
  parameter Real alpha_firm(unit = "N.s/m") = 8000 "Damping of the firm setting (near resonance)";
  parameter Real omega_soft(unit = "rad/s") = 90 "Speed above which the support goes soft";
  parameter Real omega_firm(unit = "rad/s") = 80 "Speed below which it goes firm again";
  parameter Real clearance(unit = "m") = 1e-3 "Travel before the bump stop";
  parameter Real k_stop(unit = "N/m") = 3e6 "Stiffness of the bump stop";
  parameter Real U(unit = "kg.m") = 0.2326 "Rotating imbalance";
  input Real omega(unit = "rad/s", start = 60) "Crankshaft speed";
  output Real y(unit = "m", displayUnit = "mm", start = 0, fixed = true) "Displacement of the power unit";
  output Real v(unit = "m/s", start = 0, fixed = true) "Its velocity";
  output Real F(unit = "N") "Force of the support and the bump stop";
  output Boolean soft(start = false) "The support is in its soft setting";
  output Integer switches(start = 0) "Changes of setting";
  Real theta(unit = "rad", start = 0, fixed = true) "Crank angle";
  Real F_stop(unit = "N") "Force of the bump stop";
equation
  der(theta) = omega;
  der(y) = v;
  F_stop = if y > clearance then k_stop * (y - clearance) elseif y < -clearance then k_stop * (y + clearance) else 0;
  F = c * y + (if soft then alpha_soft else alpha_firm) * v + F_stop;
  m * der(v) = -F + U * omega ^ 2 * sin(theta);
  soft = if pre(soft) then omega > omega_firm else omega > omega_soft;
  when change(soft) then
    switches = pre(switches) + 1;
  end when;
  annotation(experiment(StartTime = 0, StopTime = 5, Tolerance = 1e-8, Interval = 0.001));
end SwitchedMount;
