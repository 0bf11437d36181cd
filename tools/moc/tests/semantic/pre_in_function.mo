function f
  input Real u;
  output Real y;
algorithm
  y := pre(u);
end f;
model M
  Real x;
equation
  x = f(time);
end M;
