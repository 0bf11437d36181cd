connector Pin
  Real v;
  flow Real i;
end Pin;
connector Node
  Real v;
  Real i;
end Node;
connector Port
  Real v;
end Port;
model R
  Pin p;
  Pin n;
  parameter Real r = 1;
equation
  p.v - n.v = r * p.i;
  p.i + n.i = 0;
end R;
model M
  R r1;
  Real x;
equation
  x = time;
  connect(r1.p, x);
end M;
