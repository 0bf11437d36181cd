model M
  model C
    parameter Real x[3];
  end C;
  C c(x = ones(3), x = {1, 2, 3});
end M;
