model M
  model A
  protected
    function f
      input Real x;
      output Real y;
    algorithm
      y := 2 * x;
    end f;
  end A;
  A a;
  Real x = a.f(1.0);
end M;
