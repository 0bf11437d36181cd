within;
// The tractor-engine vibration model of TractorEngine.fmu, written in the Modelica subset that
// moc compiles (docs/language.md). Planar model with independent coordinates: frame bounce y_c
// and pitch phi at the tractor's centre of mass, power-unit displacement y_d, all from static
// equilibrium; Lagrange's equations as in docs/model.md. `moc build TractorEngine.mo` gives an
// FMU with the same interface and, for the same inputs, the same outputs as the hand-written
// one (which starts at the static equilibrium of its inputs; this one starts at rest, which is
// the same state when the inputs are zero at the start).
package TractorEngineModels "The MTZ-82 tractor with a D-243 engine on elastic-damping supports"
  type Length = Real(unit = "m");
  type Velocity = Real(unit = "m/s");
  type Angle = Real(unit = "rad");
  type AngularVelocity = Real(unit = "rad/s");
  type Force = Real(unit = "N");
  type Mass = Real(unit = "kg", min = 0);

  block Mount "Elastic-damping support with a cubic hardening term"
    parameter Real c3(unit = "N/m3") = 0 "Cubic coefficient (0: linear)";
    input Real c(unit = "N/m") "Stiffness";
    input Real alpha(unit = "N.s/m") "Damping coefficient";
    input Length delta "Deflection";
    input Velocity delta_dot "Deflection rate";
    output Force F "Force on the frame, upward";
  equation
    F = c * delta + alpha * delta_dot + c3 * delta ^ 3;
  end Mount;

  model TractorEngine "Vertical vibration of an MTZ-82 tractor with a D-243 engine on adaptive elastic-damping supports"
    // Inputs.
    input AngularVelocity omega(start = 200, min = 0) "Crankshaft angular speed";
    input Real c_d(unit = "N/m", start = 300e3, min = 0) "Stiffness of the power-unit support";
    input Real alpha_d(unit = "N.s/m", start = 3000, min = 0) "Damping coefficient of the power-unit support";
    input Real M_res(unit = "N.m", start = 0) "External resistance moment from the load, acting on the frame in pitch";
    input Length z1(start = 0) "Ground displacement under the front wheels";
    input Length z2(start = 0) "Ground displacement under the rear wheels";
    // Parameters of the paper and of published data (docs/model.md).
    parameter Mass m_tr = 3900 "Mass of the tractor, power unit included";
    parameter Mass m_d = 430 "Mass of the power unit";
    parameter Length L = 2.45 "Wheelbase";
    parameter Length h = 1.2 "Height of the centre of mass (enters no equation)";
    parameter Length d = 1.0 "Centre of mass to the power unit's centre of mass";
    parameter Mass m1 = 1560 "Static load on the front axle, as a mass";
    parameter Real J0(unit = "kg.m2") = 3500 "Pitch inertia of the frame about the centre of mass";
    parameter Real c1(unit = "N/m") = 400e3 "Front tyres' stiffness";
    parameter Real c2(unit = "N/m") = 800e3 "Rear tyres' stiffness";
    parameter Real alpha1(unit = "N.s/m") = 3000 "Front tyres' damping";
    parameter Real alpha2(unit = "N.s/m") = 5000 "Rear tyres' damping";
    parameter Real U(unit = "kg.m") = 0.2326 "Rotating imbalance of the power unit";
    parameter Real c_d3(unit = "N/m3") = 0 "Cubic support coefficient";
    parameter Length l_g = 0.45 "Hinge to the power unit's centre of mass";
    parameter Length l_s = 0.45 "Hinge to the support";
    parameter Angle theta_0 = 0 "Crank angle at the start";
    parameter Integer k = 1 "Harmonic order of the excitation";
    // Calculated parameters.
    parameter Mass m2 = m_tr - m1 "Static load on the rear axle";
    parameter Length a = L * m1 / m_tr "Centre of mass to the rear axle";
    parameter Length b = L - a "Centre of mass to the front axle";
    parameter Mass m_f = m_tr - m_d "Mass of the frame";
    parameter Length x_f = -m_d * d / m_f "The frame's own centre of mass, ahead of the tractor's";
    parameter Real lambda = l_s / l_g "Lever ratio of the support about the hinge";
    // States.
    Length y_c(start = 0, fixed = true) "Frame displacement at the centre of mass";
    output Angle phi(start = 0, fixed = true) "Pitch angle of the frame, positive nose-up";
    output Length y_d(start = 0, fixed = true) "Power unit's displacement";
    Velocity y_c_dot(start = 0, fixed = true);
    output AngularVelocity phi_dot(start = 0, fixed = true) "Pitch rate";
    output Velocity y_d_dot(start = 0, fixed = true) "Power unit's velocity";
    Angle theta(start = 0) "Crank angle";
    // Outputs.
    output Length y1 "Displacement at the front axle";
    output Length y2 "Displacement at the rear axle";
    output Velocity y1_dot;
    output Velocity y2_dot;
    output Force F_d "Force of the support on the frame";
    output Force F_u "Imbalance force on the power unit";
    output Length delta "Support stroke: extension of the power-unit support, its power-unit end minus its frame end (positive: extended)";
    Mount mount(c3 = c_d3);
  initial equation
    theta = theta_0;
  equation
    der(y_c) = y_c_dot;
    der(phi) = phi_dot;
    der(y_d) = y_d_dot;
    der(theta) = omega;
    y1 = y_c + b * phi;
    y2 = y_c - a * phi;
    y1_dot = y_c_dot + b * phi_dot;
    y2_dot = y_c_dot - a * phi_dot;
    mount.c = c_d;
    mount.alpha = alpha_d;
    delta = lambda * (y_d - y_c - d * phi);
    mount.delta = delta;
    mount.delta_dot = lambda * (y_d_dot - y_c_dot - d * phi_dot);
    F_d = mount.F;
    F_u = U * (k * omega) ^ 2 * sin(k * theta);
    m_f * der(y_c_dot) + m_f * x_f * der(phi_dot) = -c1 * (y1 - z1) - alpha1 * y1_dot - c2 * (y2 - z2) - alpha2 * y2_dot + lambda * F_d;
    m_f * x_f * der(y_c_dot) + J0 * der(phi_dot) = -b * (c1 * (y1 - z1) + alpha1 * y1_dot) + a * (c2 * (y2 - z2) + alpha2 * y2_dot) + lambda * d * F_d + M_res;
    m_d * der(y_d_dot) = -lambda * F_d + F_u;
    annotation(experiment(StartTime = 0, StopTime = 10, Tolerance = 1e-8, Interval = 0.001));
  end TractorEngine;
end TractorEngineModels;
