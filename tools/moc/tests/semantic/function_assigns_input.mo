function f
  input Real a;
  output Real b;
algorithm
  a := 1;
  b := a;
end f;
model M
  Real x = f(2);
end M;
