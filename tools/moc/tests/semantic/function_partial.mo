partial function f
  input Real a;
  output Real b;
end f;
model M
  Real x = f(2);
end M;
