// Array syntax: declarations with dimensions, subscripts and slices, constructors,
// comprehensions and reductions, ranges, element-wise operators, `each`, for-equations and
// connect of array elements.
model Arrays
  parameter Integer n = 3;
  Real[2] a[n](each start = 0, each fixed = true);
  Real x[n], y[:] = {1, 2, 3};
  Real M[2, 2] = [1, 2; 3, 4];
  Real v[2] = M * {1, 2};
  Real s = sum(x[i] ^ 2 for i in 1:n);
  Real w[n] = {i * 0.5 for i in 1:n};
  Pin p[2];
equation
  for i in 1:n, j in 1:2 loop
    der(a[i, j]) = -a[i, j] .* 2 .+ x[end - i + 1];
  end for;
  x[2:3] = y[{1, 3}] ./ 2;
  x[1] = M[1, :] * {1, 1} - M[end, 1];
  connect(p[1], p[2].q[1]);
end Arrays;

// A short class with dimensions, a conditional component, a global name and an implicit range.
model MoreArrays
  type Vector3 = Real[3];
  Vector3 v;
  Real extra = 1 if false;
  .Modelica.Units.SI.Length l = 1;
equation
  for i loop
    v[i] = i;
  end for;
end MoreArrays;
