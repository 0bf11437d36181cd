function g
  input Real u;
  output Real y;
algorithm
  y := u * u;
end g;
model M
  Real x[2](each start = 0);
  Real y[2];
equation
  der(x) = y;
  g(x[1]) = time;
  x[2] = x[1];
end M;
