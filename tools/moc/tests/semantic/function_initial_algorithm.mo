function f
  input Real a;
  output Real b;
initial algorithm
  b := a;
end f;
model M
  Real x = f(2);
end M;
