function f
  input Real u;
  output Real y;
algorithm
  y := 2 * u;
end f;
model M
  Real x(start = 0);
  Real y;
equation
  der(x) = y;
  f(x) = sin(time);
end M;
