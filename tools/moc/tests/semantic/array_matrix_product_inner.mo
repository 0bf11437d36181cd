model M
  parameter Real A[2, 3] = fill(1, 2, 3);
  parameter Real b[2] = {1, 2};
  Real y[2];
equation
  y = A * b;
end M;
