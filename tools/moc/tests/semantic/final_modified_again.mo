model M
  model T
    parameter Real b[:] = {1};
  end T;
  model PI
    parameter Real k = 1;
    T tf(final b = k * {1, 1});
  end PI;
  PI c(tf(b = {1}));
end M;
