model M
  parameter Real A[2, 2] = identity(2);
  Integer n;
equation
  n = size(A, 3);
end M;
