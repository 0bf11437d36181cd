function f
  input Real a;
  output Real b;
algorithm
  b := a;
algorithm
  b := 2 * a;
end f;
model M
  Real x = f(2);
end M;
