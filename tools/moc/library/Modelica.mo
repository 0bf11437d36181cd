// moc's Modelica library: a subset of the Modelica Standard Library's classes under their MSL
// names, connectors and parameters, written for moc (docs/library.md lists what is here and
// where it differs from the MSL). moc reads it when a model names `Modelica` and defines no
// class of that name itself.
package Modelica "The part of the Modelica Standard Library that moc ships"
  package Units "Units of the International System"
    package SI "SI quantities as Real types"
      type Time = Real(final quantity = "Time", final unit = "s");
      type Frequency = Real(final quantity = "Frequency", final unit = "Hz");
      type Length = Real(final quantity = "Length", final unit = "m");
      type Position = Real(final quantity = "Length", final unit = "m");
      type Distance = Real(final quantity = "Length", final unit = "m", min = 0);
      type Velocity = Real(final quantity = "Velocity", final unit = "m/s");
      type Acceleration = Real(final quantity = "Acceleration", final unit = "m/s2");
      type Mass = Real(final quantity = "Mass", final unit = "kg", min = 0);
      type Force = Real(final quantity = "Force", final unit = "N");
      type TranslationalSpringConstant = Real(final quantity = "TranslationalSpringConstant", final unit = "N/m");
      type TranslationalDampingConstant = Real(final quantity = "TranslationalDampingConstant", final unit = "N.s/m");
      type Angle = Real(final quantity = "Angle", final unit = "rad");
      type AngularVelocity = Real(final quantity = "AngularVelocity", final unit = "rad/s");
      type AngularAcceleration = Real(final quantity = "AngularAcceleration", final unit = "rad/s2");
      type Torque = Real(final quantity = "Torque", final unit = "N.m");
      type Inertia = Real(final quantity = "MomentOfInertia", final unit = "kg.m2", min = 0);
      type RotationalSpringConstant = Real(final quantity = "RotationalSpringConstant", final unit = "N.m/rad");
      type RotationalDampingConstant = Real(final quantity = "RotationalDampingConstant", final unit = "N.m.s/rad");
    end SI;
  end Units;

  package Constants "Mathematical and physical constants"
    constant Real pi = 3.141592653589793;
    constant Real e = 2.718281828459045;
    constant Real g_n(unit = "m/s2") = 9.80665 "standard acceleration of gravity";
  end Constants;

  package Blocks "Signal blocks"
    package Interfaces
      connector RealInput = input Real "a Real input signal";
      connector RealOutput = output Real "a Real output signal";
      partial block SO "one output"
        RealOutput y;
      end SO;
      partial block SISO "one input, one output"
        RealInput u;
        RealOutput y;
      end SISO;
      partial block SI2SO "two inputs, one output"
        RealInput u1;
        RealInput u2;
        RealOutput y;
      end SI2SO;
    end Interfaces;

    package Sources
      block Constant "y = k"
        parameter Real k(start = 1);
        extends Modelica.Blocks.Interfaces.SO;
      equation
        y = k;
      end Constant;
      block Step "offset, then offset + height from startTime"
        parameter Real height = 1;
        parameter Real offset = 0;
        parameter Modelica.Units.SI.Time startTime = 0;
        extends Modelica.Blocks.Interfaces.SO;
      equation
        y = offset + (if time < startTime then 0 else height);
      end Step;
      block Ramp "a ramp of height over duration from startTime"
        parameter Real height = 1;
        parameter Modelica.Units.SI.Time duration(min = 0, start = 2);
        parameter Real offset = 0;
        parameter Modelica.Units.SI.Time startTime = 0;
        extends Modelica.Blocks.Interfaces.SO;
      equation
        y = offset + (if time < startTime then 0 elseif time < startTime + duration then (time - startTime) * height / duration else height);
      end Ramp;
      block Sine "amplitude·sin(2π·f·(time − startTime) + phase) + offset from startTime"
        parameter Real amplitude = 1;
        parameter Modelica.Units.SI.Frequency f(start = 1);
        parameter Modelica.Units.SI.Angle phase = 0;
        parameter Real offset = 0;
        parameter Modelica.Units.SI.Time startTime = 0;
        extends Modelica.Blocks.Interfaces.SO;
      equation
        y = offset + (if time < startTime then 0 else amplitude * sin(2 * Modelica.Constants.pi * f * (time - startTime) + phase));
      end Sine;
    end Sources;

    package Math
      block Gain "y = k·u"
        parameter Real k(start = 1);
        Modelica.Blocks.Interfaces.RealInput u;
        Modelica.Blocks.Interfaces.RealOutput y;
      equation
        y = k * u;
      end Gain;
      block Add "y = k1·u1 + k2·u2"
        parameter Real k1 = 1;
        parameter Real k2 = 1;
        extends Modelica.Blocks.Interfaces.SI2SO;
      equation
        y = k1 * u1 + k2 * u2;
      end Add;
      block Feedback "y = u1 − u2"
        Modelica.Blocks.Interfaces.RealInput u1;
        Modelica.Blocks.Interfaces.RealInput u2;
        Modelica.Blocks.Interfaces.RealOutput y;
      equation
        y = u1 - u2;
      end Feedback;
    end Math;

    package Continuous
      block Integrator "y = k·∫u, from y_start"
        parameter Real k = 1;
        parameter Real y_start = 0;
        extends Modelica.Blocks.Interfaces.SISO(y(start = y_start, fixed = true));
      equation
        der(y) = k * u;
      end Integrator;
      block FirstOrder "T·der(y) + y = k·u, from y_start"
        parameter Real k = 1;
        parameter Modelica.Units.SI.Time T(start = 1);
        parameter Real y_start = 0;
        extends Modelica.Blocks.Interfaces.SISO(y(start = y_start, fixed = true));
      equation
        der(y) = (k * u - y) / T;
      end FirstOrder;
      block PI "y = k·(x + u), T·der(x) = u, from x_start"
        parameter Real k = 1;
        parameter Modelica.Units.SI.Time T(start = 1, min = 0);
        parameter Real x_start = 0;
        extends Modelica.Blocks.Interfaces.SISO;
        output Real x(start = x_start, fixed = true) "the integrator's state";
      equation
        der(x) = u / T;
        y = k * (x + u);
      end PI;
    end Continuous;
  end Blocks;

  package Mechanics
    package Translational "One-dimensional translational mechanics"
      package Interfaces
        connector Flange_a "left flange: position and the force into it"
          Modelica.Units.SI.Position s;
          flow Modelica.Units.SI.Force f;
        end Flange_a;
        connector Flange_b "right flange: position and the force into it"
          Modelica.Units.SI.Position s;
          flow Modelica.Units.SI.Force f;
        end Flange_b;
        partial model PartialTwoFlanges
          Flange_a flange_a;
          Flange_b flange_b;
        end PartialTwoFlanges;
        partial model PartialRigid "a rigid body of length L between its flanges"
          extends PartialTwoFlanges;
          Modelica.Units.SI.Position s "position of its centre";
          parameter Modelica.Units.SI.Length L = 0 "its length";
        equation
          flange_a.s = s - L / 2;
          flange_b.s = s + L / 2;
        end PartialRigid;
        partial model PartialCompliant "a compliant element: the force through it"
          extends PartialTwoFlanges;
          Modelica.Units.SI.Distance s_rel(start = 0) "relative position, flange_b.s − flange_a.s";
          Modelica.Units.SI.Force f "force from flange_a to flange_b";
        equation
          s_rel = flange_b.s - flange_a.s;
          flange_b.f = f;
          flange_a.f = -f;
        end PartialCompliant;
      end Interfaces;

      package Components
        model Fixed "a flange fixed at s0"
          parameter Modelica.Units.SI.Position s0 = 0;
          Modelica.Mechanics.Translational.Interfaces.Flange_b flange;
        equation
          flange.s = s0;
        end Fixed;
        model Mass "a sliding mass"
          parameter Modelica.Units.SI.Mass m(min = 0, start = 1);
          extends Modelica.Mechanics.Translational.Interfaces.PartialRigid;
          Modelica.Units.SI.Velocity v "velocity";
          Modelica.Units.SI.Acceleration a "acceleration";
        equation
          v = der(s);
          a = der(v);
          m * a = flange_a.f + flange_b.f;
        end Mass;
        model Spring "a linear spring"
          parameter Modelica.Units.SI.TranslationalSpringConstant c(final min = 0, start = 1);
          parameter Modelica.Units.SI.Distance s_rel0 = 0 "unstretched length";
          extends Modelica.Mechanics.Translational.Interfaces.PartialCompliant;
        equation
          f = c * (s_rel - s_rel0);
        end Spring;
        model Damper "a linear damper"
          parameter Modelica.Units.SI.TranslationalDampingConstant d(final min = 0, start = 0);
          extends Modelica.Mechanics.Translational.Interfaces.PartialCompliant;
          Modelica.Units.SI.Velocity v_rel "relative velocity";
        equation
          v_rel = der(s_rel);
          f = d * v_rel;
        end Damper;
        model SpringDamper "a linear spring and damper in parallel"
          parameter Modelica.Units.SI.TranslationalSpringConstant c(final min = 0, start = 1);
          parameter Modelica.Units.SI.TranslationalDampingConstant d(final min = 0, start = 1);
          parameter Modelica.Units.SI.Position s_rel0 = 0 "unstretched length";
          extends Modelica.Mechanics.Translational.Interfaces.PartialCompliant;
          Modelica.Units.SI.Velocity v_rel "relative velocity";
        equation
          v_rel = der(s_rel);
          f = c * (s_rel - s_rel0) + d * v_rel;
        end SpringDamper;
      end Components;

      package Sources
        model Force "a force from a signal, acting on flange in its positive direction"
          Modelica.Blocks.Interfaces.RealInput f "the force (N)";
          Modelica.Mechanics.Translational.Interfaces.Flange_b flange;
        equation
          flange.f = -f;
        end Force;
        model Position "a flange moved exactly as a signal says"
          Modelica.Blocks.Interfaces.RealInput s_ref "the position (m)";
          Modelica.Mechanics.Translational.Interfaces.Flange_b flange;
        equation
          flange.s = s_ref;
        end Position;
      end Sources;

      package Sensors
        model PositionSensor "the absolute position of a flange"
          Modelica.Mechanics.Translational.Interfaces.Flange_a flange;
          Modelica.Blocks.Interfaces.RealOutput s "position (m)";
        equation
          s = flange.s;
          flange.f = 0;
        end PositionSensor;
        model ForceSensor "the force from flange_a to flange_b"
          Modelica.Mechanics.Translational.Interfaces.Flange_a flange_a;
          Modelica.Mechanics.Translational.Interfaces.Flange_b flange_b;
          Modelica.Blocks.Interfaces.RealOutput f "force (N)";
        equation
          flange_a.s = flange_b.s;
          flange_a.f = f;
          flange_b.f = -f;
        end ForceSensor;
      end Sensors;
    end Translational;

    package Rotational "One-dimensional rotational mechanics"
      package Interfaces
        connector Flange_a "left flange: angle and the torque into it"
          Modelica.Units.SI.Angle phi;
          flow Modelica.Units.SI.Torque tau;
        end Flange_a;
        connector Flange_b "right flange: angle and the torque into it"
          Modelica.Units.SI.Angle phi;
          flow Modelica.Units.SI.Torque tau;
        end Flange_b;
        partial model PartialTwoFlanges
          Flange_a flange_a;
          Flange_b flange_b;
        end PartialTwoFlanges;
        partial model PartialCompliant "a compliant element: the torque through it"
          extends PartialTwoFlanges;
          Modelica.Units.SI.Angle phi_rel(start = 0) "relative angle, flange_b.phi − flange_a.phi";
          Modelica.Units.SI.Torque tau "torque from flange_a to flange_b";
        equation
          phi_rel = flange_b.phi - flange_a.phi;
          flange_b.tau = tau;
          flange_a.tau = -tau;
        end PartialCompliant;
      end Interfaces;

      package Components
        model Fixed "a flange fixed at phi0"
          parameter Modelica.Units.SI.Angle phi0 = 0;
          Modelica.Mechanics.Rotational.Interfaces.Flange_b flange;
        equation
          flange.phi = phi0;
        end Fixed;
        model Inertia "a rotating inertia"
          parameter Modelica.Units.SI.Inertia J(min = 0, start = 1);
          extends Modelica.Mechanics.Rotational.Interfaces.PartialTwoFlanges;
          Modelica.Units.SI.Angle phi "angle";
          Modelica.Units.SI.AngularVelocity w "speed";
          Modelica.Units.SI.AngularAcceleration a "angular acceleration";
        equation
          phi = flange_a.phi;
          phi = flange_b.phi;
          w = der(phi);
          a = der(w);
          J * a = flange_a.tau + flange_b.tau;
        end Inertia;
        model Spring "a linear torsional spring"
          parameter Modelica.Units.SI.RotationalSpringConstant c(final min = 0, start = 1e5);
          parameter Modelica.Units.SI.Angle phi_rel0 = 0;
          extends Modelica.Mechanics.Rotational.Interfaces.PartialCompliant;
        equation
          tau = c * (phi_rel - phi_rel0);
        end Spring;
        model Damper "a linear torsional damper"
          parameter Modelica.Units.SI.RotationalDampingConstant d(final min = 0, start = 0);
          extends Modelica.Mechanics.Rotational.Interfaces.PartialCompliant;
          Modelica.Units.SI.AngularVelocity w_rel "relative speed";
        equation
          w_rel = der(phi_rel);
          tau = d * w_rel;
        end Damper;
        model SpringDamper "a linear torsional spring and damper in parallel"
          parameter Modelica.Units.SI.RotationalSpringConstant c(final min = 0, start = 1e5);
          parameter Modelica.Units.SI.RotationalDampingConstant d(final min = 0, start = 0);
          parameter Modelica.Units.SI.Angle phi_rel0 = 0;
          extends Modelica.Mechanics.Rotational.Interfaces.PartialCompliant;
          Modelica.Units.SI.AngularVelocity w_rel "relative speed";
        equation
          w_rel = der(phi_rel);
          tau = c * (phi_rel - phi_rel0) + d * w_rel;
        end SpringDamper;
        model IdealGear "an ideal gear: flange_a.phi = ratio·flange_b.phi"
          parameter Real ratio(start = 1) "transmission ratio";
          extends Modelica.Mechanics.Rotational.Interfaces.PartialTwoFlanges;
        equation
          flange_a.phi = ratio * flange_b.phi;
          0 = ratio * flange_a.tau + flange_b.tau;
        end IdealGear;
      end Components;

      package Sources
        model Torque "a torque from a signal, acting on flange in its positive direction"
          Modelica.Blocks.Interfaces.RealInput tau "the torque (N.m)";
          Modelica.Mechanics.Rotational.Interfaces.Flange_b flange;
        equation
          flange.tau = -tau;
        end Torque;
        model Speed "a flange turned exactly at the speed a signal says"
          Modelica.Blocks.Interfaces.RealInput w_ref "the speed (rad/s)";
          Modelica.Mechanics.Rotational.Interfaces.Flange_b flange;
          Modelica.Units.SI.Angle phi(start = 0, fixed = true);
        equation
          phi = flange.phi;
          der(phi) = w_ref;
        end Speed;
      end Sources;

      package Sensors
        model AngleSensor "the absolute angle of a flange"
          Modelica.Mechanics.Rotational.Interfaces.Flange_a flange;
          Modelica.Blocks.Interfaces.RealOutput phi "angle (rad)";
        equation
          phi = flange.phi;
          flange.tau = 0;
        end AngleSensor;
        model SpeedSensor "the absolute speed of a flange"
          Modelica.Mechanics.Rotational.Interfaces.Flange_a flange;
          Modelica.Blocks.Interfaces.RealOutput w "speed (rad/s)";
        equation
          w = der(flange.phi);
          flange.tau = 0;
        end SpeedSensor;
      end Sensors;
    end Rotational;
  end Mechanics;
end Modelica;
