// Component declarations: prefixes, several names, bindings, modifications, visibility.
model Components
  Real x, y(start = 1), z = 2 "third";
  final parameter Real k(min = 0) = 1.5 "gain" annotation(Dialog(group = "Gains"));
  constant Integer n = 3;
  discrete Boolean b;
  input Real u "input";
  output Real v;
  parameter input Real p;
  Modelica.Units.SI.Length len;
  Real 'quoted name'(start = 0);
protected
  Real hidden = x + 1;
  parameter String label = "A \"quoted\" label\n";
public
  Real shown;
end Components;

// An expandable connector.
expandable connector Bus
  Real speed;
end Bus;
