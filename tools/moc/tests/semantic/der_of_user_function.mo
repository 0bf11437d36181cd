model M
  function f
    input Real u;
    output Real y;
  algorithm
    y := 2 * u;
  end f;
  Real x(start = 1, fixed = true);
  Real y;
equation
  der(x) = -x;
  y = der(f(x));
end M;
