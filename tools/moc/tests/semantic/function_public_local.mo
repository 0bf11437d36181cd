function f
  input Real a;
  output Real b;
  Real c;
algorithm
  c := a;
  b := c;
end f;
model M
  Real x = f(2);
end M;
