within;
// The tractor-engine vibration model of TractorEngine.fmu built from components: the frame as a
// planar rigid bar (bounce and pitch), the tyres as the library's spring-dampers on the road
// profile, the power unit as the library's mass on a hinged lever, its elastic-damping support
// with time-varying stiffness and damping, and the imbalance as the library's force source driven
// by a block that integrates the crank angle. The physics is that of examples/TractorEngine.mo
// and docs/model.md (section 2); connected, the components give exactly its equations. The model
// has TractorEngine.mo's inputs, outputs and parameters, so its FMU, ComponentTractorEngine.fmu,
// is a drop-in replacement for TractorEngine.fmu.
package TractorEngineComponents "The MTZ-82 tractor with a D-243 engine, assembled from components"
  import SI = Modelica.Units.SI;
  import Modelica.Mechanics.Translational;

  model PlanarFrame "A rigid bar moving in the vertical plane: bounce s and pitch phi (small angles) of a reference point, translational flanges at four points along it"
    parameter SI.Mass m "Mass";
    parameter SI.Inertia J "Pitch moment of inertia about the reference point (not about the centre of mass)";
    parameter SI.Position x_cm = 0 "Centre of mass, ahead of the reference point";
    parameter SI.Position x_front "Front flange, ahead of the reference point";
    parameter SI.Position x_rear "Rear flange, ahead of the reference point (negative: behind)";
    parameter SI.Position x_hinge "Hinge flange, ahead of the reference point";
    parameter SI.Position x_mount "Mount flange, ahead of the reference point";
    Translational.Interfaces.Flange_a front "At x_front";
    Translational.Interfaces.Flange_a rear "At x_rear";
    Translational.Interfaces.Flange_a hinge "At x_hinge";
    Translational.Interfaces.Flange_a mount "At x_mount";
    Modelica.Mechanics.Rotational.Interfaces.Flange_a pitch "The pitch angle, and an external moment about the reference point";
    SI.Position s(start = 0, fixed = true) "Vertical displacement of the reference point, up positive";
    SI.Angle phi(start = 0, fixed = true) "Pitch angle, nose-up positive";
    SI.Velocity v(start = 0, fixed = true) "Vertical velocity of the reference point";
    SI.AngularVelocity w(start = 0, fixed = true) "Pitch rate";
  equation
    v = der(s);
    w = der(phi);
    front.s = s + x_front * phi;
    rear.s = s + x_rear * phi;
    hinge.s = s + x_hinge * phi;
    mount.s = s + x_mount * phi;
    pitch.phi = phi;
    // Newton and Euler about the reference point, which is not the centre of mass.
    m * (der(v) + x_cm * der(w)) = front.f + rear.f + hinge.f + mount.f;
    m * x_cm * der(v) + J * der(w) = x_front * front.f + x_rear * rear.f + x_hinge * hinge.f + x_mount * mount.f + pitch.tau;
  end PlanarFrame;

  model HingedLever "A massless rigid lever turning by a small angle about a hinge, with flanges at the hinge and at l_body and l_mount ahead of it"
    parameter SI.Length l_body "Hinge to the body flange";
    parameter SI.Length l_mount "Hinge to the mount flange";
    Translational.Interfaces.Flange_a hinge "At the hinge";
    Translational.Interfaces.Flange_b body "At l_body";
    Translational.Interfaces.Flange_b mount "At l_mount";
    SI.Angle psi "Absolute angle of the lever, nose-up positive";
  equation
    body.s = hinge.s + l_body * psi;
    mount.s = hinge.s + l_mount * psi;
    0 = hinge.f + body.f + mount.f;
    0 = l_body * body.f + l_mount * mount.f;
  end HingedLever;

  model Support "Elastic-damping support whose stiffness and damping are signals, with a cubic hardening term; s_rel is the stroke from the static length"
    extends Translational.Interfaces.PartialCompliant;
    parameter Real c3(unit = "N/m3") = 0 "Cubic coefficient (0: linear)";
    Modelica.Blocks.Interfaces.RealInput c(unit = "N/m") "Stiffness";
    Modelica.Blocks.Interfaces.RealInput d(unit = "N.s/m") "Damping coefficient";
    SI.Velocity v_rel "Stroke rate";
  equation
    v_rel = der(s_rel);
    f = c * s_rel + d * v_rel + c3 * s_rel ^ 3;
  end Support;

  block ImbalanceForce "The force of a rotating imbalance, U*(k*w)^2*sin(k*theta), with the crank angle theta integrated from the speed"
    parameter Real U(unit = "kg.m") "Imbalance: mass times eccentricity";
    // The harmonic order is a whole number, declared Real here: moc cannot yet generate an
    // Integer parameter bound to another parameter (imbalance(k = k) with both Integer).
    parameter Real k = 1 "Harmonic order";
    parameter SI.Angle theta_0 = 0 "Crank angle at the start";
    Modelica.Blocks.Interfaces.RealInput w(unit = "rad/s") "Crank speed";
    Modelica.Blocks.Interfaces.RealOutput F(unit = "N") "Force";
    SI.Angle theta(start = theta_0, fixed = true) "Crank angle";
  equation
    der(theta) = w;
    F = U * (k * w) ^ 2 * sin(k * theta);
  end ImbalanceForce;

  model ComponentTractorEngine "Vertical vibration of an MTZ-82 tractor with a D-243 engine on adaptive elastic-damping supports, from components"
    // Inputs.
    Modelica.Blocks.Interfaces.RealInput omega(unit = "rad/s", start = 200, min = 0) "Crankshaft angular speed";
    Modelica.Blocks.Interfaces.RealInput c_d(unit = "N/m", start = 300e3, min = 0) "Stiffness of the power-unit support";
    Modelica.Blocks.Interfaces.RealInput alpha_d(unit = "N.s/m", start = 3000, min = 0) "Damping coefficient of the power-unit support";
    Modelica.Blocks.Interfaces.RealInput M_res(unit = "N.m", start = 0) "External resistance moment from the load, acting on the frame in pitch";
    Modelica.Blocks.Interfaces.RealInput z1(unit = "m", start = 0) "Ground displacement under the front wheels";
    Modelica.Blocks.Interfaces.RealInput z2(unit = "m", start = 0) "Ground displacement under the rear wheels";
    // Parameters, as in TractorEngine.mo (docs/model.md, section 6).
    parameter SI.Mass m_tr = 3900 "Mass of the tractor, power unit included";
    parameter SI.Mass m_d = 430 "Mass of the power unit";
    parameter SI.Length L = 2.45 "Wheelbase";
    parameter SI.Length h = 1.2 "Height of the centre of mass (enters no equation)";
    parameter SI.Length d = 1.0 "Centre of mass to the power unit's centre of mass";
    parameter SI.Mass m1 = 1560 "Static load on the front axle, as a mass";
    parameter Real J0(unit = "kg.m2") = 3500 "Pitch inertia of the frame about the centre of mass";
    parameter Real c1(unit = "N/m") = 400e3 "Front tyres' stiffness";
    parameter Real c2(unit = "N/m") = 800e3 "Rear tyres' stiffness";
    parameter Real alpha1(unit = "N.s/m") = 3000 "Front tyres' damping";
    parameter Real alpha2(unit = "N.s/m") = 5000 "Rear tyres' damping";
    parameter Real U(unit = "kg.m") = 0.2326 "Rotating imbalance of the power unit";
    parameter Real c_d3(unit = "N/m3") = 0 "Cubic support coefficient";
    parameter SI.Length l_g = 0.45 "Hinge to the power unit's centre of mass";
    parameter SI.Length l_s = 0.45 "Hinge to the support";
    parameter SI.Angle theta_0 = 0 "Crank angle at the start";
    parameter Integer k = 1 "Harmonic order of the excitation";
    // Calculated parameters.
    parameter SI.Mass m2 = m_tr - m1 "Static load on the rear axle";
    parameter SI.Length a = L * m1 / m_tr "Centre of mass to the rear axle";
    parameter SI.Length b = L - a "Centre of mass to the front axle";
    parameter SI.Mass m_f = m_tr - m_d "Mass of the frame";
    parameter SI.Length x_f = -m_d * d / m_f "The frame's own centre of mass, ahead of the tractor's";
    // Components. The frame's reference point is G, the centre of mass of the whole tractor; the
    // hinge is l_g behind the power unit's centre of mass, the support l_s ahead of the hinge.
    PlanarFrame frame(m = m_f, J = J0, x_cm = x_f, x_front = b, x_rear = -a, x_hinge = d - l_g, x_mount = d - l_g + l_s);
    Translational.Sources.Position frontGround "Road under the front wheels";
    Translational.Sources.Position rearGround "Road under the rear wheels";
    Translational.Components.SpringDamper frontTyres(c = c1, d = alpha1);
    Translational.Components.SpringDamper rearTyres(c = c2, d = alpha2);
    Support support(c3 = c_d3) "From the frame (flange_a) to the power unit (flange_b)";
    HingedLever lever(l_body = l_g, l_mount = l_s) "The power unit's hinge kinematics";
    Translational.Components.Mass powerUnit(m = m_d, s(start = 0, fixed = true), v(start = 0, fixed = true)) "The power unit, a concentrated mass";
    ImbalanceForce imbalance(U = U, k = k, theta_0 = theta_0);
    Translational.Sources.Force imbalanceForce;
    Modelica.Mechanics.Rotational.Sources.Torque resistance "M_res on the frame";
    // Outputs.
    output SI.Length y1 "Displacement at the front axle";
    output SI.Length y2 "Displacement at the rear axle";
    output SI.Velocity y1_dot;
    output SI.Velocity y2_dot;
    output SI.Angle phi "Pitch angle of the frame, positive nose-up";
    output SI.AngularVelocity phi_dot "Pitch rate";
    output SI.Length y_d "Power unit's displacement";
    output SI.Velocity y_d_dot "Power unit's velocity";
    output SI.Force F_d "Force of the support on the frame";
    output SI.Force F_u "Imbalance force on the power unit";
    output SI.Length delta "Support stroke: extension of the power-unit support, its power-unit end minus its frame end (positive: extended)";
  equation
    connect(z1, frontGround.s_ref);
    connect(z2, rearGround.s_ref);
    connect(frontGround.flange, frontTyres.flange_a);
    connect(frontTyres.flange_b, frame.front);
    connect(rearGround.flange, rearTyres.flange_a);
    connect(rearTyres.flange_b, frame.rear);
    connect(M_res, resistance.tau);
    connect(resistance.flange, frame.pitch);
    connect(frame.mount, support.flange_a);
    connect(support.flange_b, lever.mount);
    connect(c_d, support.c);
    connect(alpha_d, support.d);
    connect(frame.hinge, lever.hinge);
    connect(lever.body, powerUnit.flange_a);
    connect(omega, imbalance.w);
    connect(imbalance.F, imbalanceForce.f);
    connect(imbalanceForce.flange, powerUnit.flange_b);
    y1 = frame.front.s;
    y2 = frame.rear.s;
    y1_dot = der(y1);
    y2_dot = der(y2);
    phi = frame.phi;
    phi_dot = frame.w;
    y_d = powerUnit.s;
    y_d_dot = powerUnit.v;
    F_d = support.f;
    F_u = imbalance.F;
    delta = support.s_rel;
    annotation(experiment(StartTime = 0, StopTime = 10, Tolerance = 1e-8, Interval = 0.001));
  end ComponentTractorEngine;
end TractorEngineComponents;
